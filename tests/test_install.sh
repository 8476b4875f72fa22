#!/usr/bin/env bash
# cmake --install puts the library, headers, pkg-config file and CLI under a prefix,
# and examples/print_model.c builds against the installed library and runs.
set -euo pipefail
: "${FSS_BUILD_DIR:?}" "${FSS_SOURCE_DIR:?}"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cmake --install "$FSS_BUILD_DIR" --prefix "$tmp/prefix" >/dev/null
pc=$(find "$tmp/prefix" -name fss.pc | head -1)
[ -n "$pc" ] || { echo "no fss.pc installed"; exit 1; }
[ -f "$tmp/prefix/include/fss/fss.h" ] || { echo "headers not installed"; exit 1; }
[ -x "$tmp/prefix/bin/fss" ] || { echo "CLI not installed"; exit 1; }
export PKG_CONFIG_PATH=$(dirname "$pc")
pc_args=(--define-variable=prefix="$tmp/prefix")
libdir=$(pkg-config "${pc_args[@]}" --variable=libdir fss)
san=()
[ -n "${FSS_SANITIZED:-}" ] && san=(-fsanitize=address,undefined)
cc -std=c17 -Wall -Wextra -Werror "${san[@]}" "$FSS_SOURCE_DIR/examples/print_model.c" $(pkg-config "${pc_args[@]}" --cflags --libs fss) \
   -Wl,-rpath,"$libdir" -o "$tmp/print_model"
out=$("$tmp/print_model")
echo "$out"
grep -q "mean wind at 145 m: 12.27" <<<"$out" || { echo "unexpected example output"; exit 1; }
cc -std=c17 -Wall -Wextra -Werror "${san[@]}" "$FSS_SOURCE_DIR/examples/user_controller.c" \
   $(pkg-config "${pc_args[@]}" --cflags --libs fss) -Wl,-rpath,"$libdir" -o "$tmp/user_controller"
out=$("$tmp/user_controller")
echo "$out"
grep -q "counter-rotating dynamic controller, 120 s: terminal error" <<<"$out" || { echo "user controller example failed"; exit 1; }
"$tmp/prefix/bin/fss" --version | grep -q '^fss ' || { echo "installed CLI does not run"; exit 1; }
echo "install: 3 passed, 0 failed"
