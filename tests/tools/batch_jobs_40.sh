#!/bin/sh
# The 40-job manifest the sharding tests run (batch_parallel_test.sh, batch_slurm_test.sh): the built-in scene
# from 40 places, at two sizes, with and without MSAA; outputs relative to the working folder.
i=0
while [ $i -lt 40 ]; do
  printf '{"outputs": ["{index:02}.png"], "width": %d, "height": 48, "msaa": %d, "look_from": [%d, %d.5, 16]}\n' \
    $((48 + 16 * (i % 2))) $((1 + 3 * (i % 2))) $((i % 9 - 4)) $((i % 3))
  i=$((i + 1))
done
