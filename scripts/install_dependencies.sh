#!/bin/sh
# Installs the Debian 12 packages Whisker Weaving needs (build, tests, docs).
set -eu
SUDO=""
if [ "$(id -u)" != 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update
$SUDO apt-get install -y --no-install-recommends \
  ca-certificates cmake make g++ \
  libcgal-dev libboost-dev libeigen3-dev libgmp-dev libmpfr-dev \
  catch2 liblbfgspp-dev libtbb-dev libexodusii-dev libnetcdf-dev \
  python3 python3-dev python3-numpy python3-vtk9 python3-meshio python3-netcdf4 pybind11-dev \
  zlib1g-dev python3-gmsh gmsh-doc xvfb \
  doxygen
