#!/bin/bash
# Build the Bullet pour harness (tools/reference/bullet-pour/README.md) into this directory.
# Installs Debian's libbullet-dev when it is missing. Not part of vdbpack's build or CI.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
if ! pkg-config --exists bullet; then
    echo "build.sh: installing libbullet-dev (Debian's Bullet)" >&2
    apt-get update -qq && apt-get install -y -qq libbullet-dev pkg-config >&2
fi
g++ -O2 -std=c++17 -Wall -Wextra -o "$here/pour" "$here/pour.cpp" $(pkg-config --cflags --libs bullet)
echo "$here/pour"
