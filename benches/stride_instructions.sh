#!/bin/sh
# Instructions per stride of every planar preset, Walker2D and
# DescribedWalker, plain and with the Jacobian, counted by callgrind over
# the strides alone (examples/stride_count.rs's `strides_counted`).
# Usage: benches/stride_instructions.sh [count] (from the repository root).
set -e
count=${1:-10}
cargo build --release --example stride_count -q
bin=target/release/examples/stride_count
for preset in compass round_feet mcgeer_kneed mcgeer_released mcgeer_locked garcia_physical; do
    for what in plain jac; do
        line="$preset $what:"
        for walker in "" --described; do
            out=$(mktemp)
            valgrind --tool=callgrind --callgrind-out-file="$out" \
                --toggle-collect='*strides_counted*' "$bin" "$what" "$count" "$preset" $walker \
                >/dev/null 2>&1
            ir=$(grep '^summary:' "$out" | awk '{print $2}')
            rm -f "$out"
            label=${walker#--}
            line="$line ${label:-walker2d} $((ir / count))"
        done
        echo "$line"
    done
done
