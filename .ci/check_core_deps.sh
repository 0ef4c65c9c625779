#!/usr/bin/env bash
# The solver core depends on no GPU, window, UI or command-line crate, and the Python extension on
# the core alone (not on the application): Cargo's own dependency graph says so.
set -euo pipefail
cd "$(dirname "$0")/.."
bad=$(cargo tree -p cdpr-core -e normal --prefix none --offline 2>/dev/null \
  | grep -E '^(wgpu|egui|egui-wgpu|egui-winit|winit|clap|indicatif|image|rfd|pollster) ' || true)
if [ -n "$bad" ]; then
  echo "cdpr-core depends on crates the core must not use:" >&2
  echo "$bad" >&2
  exit 1
fi
direct=$(cargo tree -p cdpr-python -e normal --depth 1 --prefix none --offline 2>/dev/null | sed 1d)
if echo "$direct" | grep -qE '^cdpr v'; then
  echo "the Python extension depends on the application crate cdpr; it may use cdpr-core only" >&2
  exit 1
fi
if ! echo "$direct" | grep -qE '^cdpr-core v'; then
  echo "the Python extension does not depend on cdpr-core" >&2
  exit 1
fi
if grep -rn 'cdpr::' python/src; then
  echo "python/src names the application crate (cdpr::); use cdpr_core" >&2
  exit 1
fi
echo "cdpr-core: no GPU, window, UI or CLI crate; the Python extension depends on cdpr-core alone"
