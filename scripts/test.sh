#!/usr/bin/env bash
# The whole test suite: every crate's tests, then the YAML tree tests under trees/.
# The second step runs the binary the first one built: `cargo run` would resolve the sous
# package's features alone and rebuild Rapier and OpenCV a second time.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/deps.sh --tests
cargo test --workspace
"${CARGO_TARGET_DIR:-target}/debug/sous" test trees/
