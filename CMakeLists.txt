# The LAMMPS plugin of ehdcollide (pair_style ehd/wet, fix ehd/wall), built at install by scikit-build-core.
# Everything else in the package is pure Python: without a C++ compiler the package installs without the plugin.
cmake_minimum_required(VERSION 3.18)
project(ehdcollide_lammps_plugin LANGUAGES NONE)

include(CheckLanguage)
check_language(CXX)
if(NOT CMAKE_CXX_COMPILER)
  message(WARNING "ehdcollide: no C++ compiler found: installing WITHOUT the LAMMPS plugin "
                  "(pair_style ehd/wet, fix ehd/wall). The Python package works; to get the plugin, install a "
                  "C++ compiler (e.g. apt-get install g++) and reinstall ehdcollide.")
  return()
endif()
enable_language(CXX)

# The headers of the lammps wheel and the mpi.h of the mpich wheel (both exact build requirements), found
# through Python: the wheel's own CMake config computes a wrong prefix.
find_package(Python REQUIRED COMPONENTS Interpreter)
execute_process(
  COMMAND "${Python_EXECUTABLE}" -c [=[
import importlib.util, os
from importlib import metadata
spec = importlib.util.find_spec("lammps")
print(os.path.join(spec.submodule_search_locations[0], "include", "lammps"))
mpih = [f for f in metadata.files("mpich") if f.name == "mpi.h"]
print(os.path.dirname(os.path.realpath(mpih[0].locate())))
]=]
  OUTPUT_VARIABLE EHD_INCLUDES OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE EHD_FOUND)
if(NOT EHD_FOUND EQUAL 0)
  message(FATAL_ERROR "ehdcollide: the lammps and mpich wheels (build requirements) were not found by ${Python_EXECUTABLE}")
endif()
string(REPLACE "\n" ";" EHD_INCLUDES "${EHD_INCLUDES}")
list(GET EHD_INCLUDES 0 LAMMPS_INCLUDE_DIR)
list(GET EHD_INCLUDES 1 MPI_INCLUDE_DIR)
foreach(header "${LAMMPS_INCLUDE_DIR}/pair.h" "${MPI_INCLUDE_DIR}/mpi.h")
  if(NOT EXISTS "${header}")
    message(FATAL_ERROR "ehdcollide: ${header} not found (lammps or mpich wheel of another layout?)")
  endif()
endforeach()
message(STATUS "ehdcollide: LAMMPS headers ${LAMMPS_INCLUDE_DIR}, mpi.h ${MPI_INCLUDE_DIR}")

file(GLOB EHD_PLUGIN_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/lammps_plugin/*.cpp")
# law_capi.cpp, bridge_capi.cpp: the C shims through which tests call the law, not part of the plugin
list(FILTER EHD_PLUGIN_SOURCES EXCLUDE REGEX "_capi\\.cpp$")
add_library(ehdplugin MODULE ${EHD_PLUGIN_SOURCES})
set_target_properties(ehdplugin PROPERTIES PREFIX "" SUFFIX ".so" CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON
                                           CXX_VISIBILITY_PRESET hidden)
target_include_directories(ehdplugin PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/src/lammps_plugin"
                                             "${LAMMPS_INCLUDE_DIR}" "${MPI_INCLUDE_DIR}")
# The library's integer sizes; MPICH's default ABI (not MPI_ABI); no fused multiply-add, so that the law
# computes what its Python reference computes; no errno from sqrt and no FP traps (the flags of
# tests/test_law_cxx.py: neither changes a result, both let the compiler keep sqrt inline). Symbols (LAMMPS,
# MPI) resolve from the host process.
target_compile_definitions(ehdplugin PRIVATE LAMMPS_SMALLBIG)
target_compile_options(ehdplugin PRIVATE -O2 -ffp-contract=off -fno-math-errno -fno-trapping-math)

if(DEFINED SKBUILD_PLATLIB_DIR)
  install(TARGETS ehdplugin LIBRARY DESTINATION "${SKBUILD_PLATLIB_DIR}/ehdcollide/plugin")
else()
  install(TARGETS ehdplugin LIBRARY DESTINATION "${CMAKE_INSTALL_PREFIX}")
endif()
