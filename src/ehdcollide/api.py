"""Placeholder replaced below."""
def collide(*a, **k):
    raise NotImplementedError
