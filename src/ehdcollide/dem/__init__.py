"""The many-body side: collide_many, the pair contact law for DEM codes, restitution tables."""
