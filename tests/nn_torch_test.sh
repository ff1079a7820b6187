#!/usr/bin/env bash
# The set Q-network and the Double DQN update against an independent implementation: bench_ddqn writes two
# networks (the shipped model's, attention; the library's default, pooled), their initial weights and
# batches of transitions over 20- and 100-item sets, and the losses of its first five updates; PyTorch
# (bench/baselines/ddqn_torch.py: nn.Linear, nn.MultiheadAttention, autograd, torch.optim.Adam, F.huber_loss,
# clip_grad_norm_) trains the same network on the same batches and must reproduce every loss to a relative
# 1e-4. The loss of update k depends on the weights after k - 1 updates, so the forward pass, the
# gradients, the clipping and Adam all take part. Nothing is timed.
# Usage: nn_torch_test.sh BUILD/bench/bench_ddqn SOURCE_DIR
set -uo pipefail
bench_ddqn=$1
source_dir=$2
source "$(dirname "$0")/test_support.sh"

"$bench_ddqn" --write-torch-inputs="$work" || fail "bench_ddqn --write-torch-inputs exited $?"
for network in shipped pooled; do
  for n in 20 100; do
    inputs=$work/ddqn_${network}_n$n.json
    [[ -f $inputs ]] || { fail "no $inputs"; continue; }
    /usr/bin/python3 "$source_dir/bench/baselines/ddqn_torch.py" "$inputs" --check-only >"$work/out.txt" 2>&1 ||
      fail "$network, n = $n: PyTorch does not reproduce the C++ losses: $(cat "$work/out.txt")"
  done
done
# The check can fail: one weight changed in the file PyTorch reads must break the agreement.
/usr/bin/python3 - "$work/ddqn_shipped_n20" <<'PY' || fail "could not perturb a weight"
import json, sys, numpy as np
stem = sys.argv[1]
settings = json.load(open(stem + ".json"))
block = next(b for b in settings["blocks"] if b["name"] == "attention.qkv.weight")
raw = bytearray(open(stem + ".bin", "rb").read())
values = np.frombuffer(raw, dtype=np.float32)  # the parameters are the file's first array
values[block["offset"] + 40] += 0.5
open(stem + ".bin", "wb").write(raw)
PY
if /usr/bin/python3 "$source_dir/bench/baselines/ddqn_torch.py" "$work/ddqn_shipped_n20.json" --check-only \
  >"$work/out.txt" 2>&1; then
  fail "a perturbed attention weight still passed the loss check"
fi
finish "nn_torch"
