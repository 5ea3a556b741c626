#!/usr/bin/env bash
# CPU benchmarks, one command: SPH particle-steps/s (1e4 and 1e5 particles, 1 and 2 threads)
# and wall seconds per simulated second (WCSPH and DFSPH, as shared/reference/PEERS.md counts),
# marching-cubes voxels/s and triangles/s, and render + encode frames/s at 1280x720.
# Builds first (scripts/setup.sh). Numbers depend on the machine: quote them with its name.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh >/dev/null
echo "== SPH (CPU backend)"
build/bench/sph/bench_sph --particles=10000,100000 --threads=1,2
echo "== SPH per simulated second, 1 s of the dam break at PEERS.md's particle counts (2 threads)"
build/bench/sph/bench_sph --solver=wcsph,dfsph --particles=6859 --threads=2 --frames=60
build/bench/sph/bench_sph --solver=dfsph --particles=59319 --threads=2 --frames=60
echo "== Surface: metaball field + marching cubes (CPU backend)"
build/bench/surface/bench_surface
echo "== Render + encode, 1280x720, default scene, 30 frames (per-stage times per frame)"
build/fluidsim render scenes/dam_break.json --frames 30 --size 1280x720 \
  --out render_out/bench/dam_break_720p.mp4 2>&1 | grep 'frames in'
