#!/usr/bin/env bash
# The main job on a fresh Debian 12 machine: install dependencies, build, run the default ensemble
# on 2 ranks (ensembles/default.toml → out/default.h5) and print its summary.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh
mkdir -p out
bash jobs/local.sh ensembles/default.toml out/default.h5 --force
