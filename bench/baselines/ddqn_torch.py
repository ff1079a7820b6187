#!/usr/bin/python3
"""The Double DQN training step of bench/ddqn_bench.cpp in PyTorch, written the way PyTorch users write it:
an nn.Module of nn.Linear layers (and nn.MultiheadAttention for the attention architecture), the
variable-size sets padded with masks (masked attention, mean and max pooling),
torch.optim.Adam, F.huber_loss, clip_grad_norm_, a target network evaluated under torch.no_grad(). The
weights, the batches and the settings are the ones bench_ddqn --write-torch-inputs wrote, so that both sides
train the same network on the same data: this script first checks that its first updates' losses equal the
C++ ones, and only then times.

Usage: ddqn_torch.py INPUTS.json [--threads=N] [--configuration=LABEL] [--check-only]   (N = 0: PyTorch's default)
Prints one JSON line: steps/s (the median repetition), every repetition's, the loss check, the settings.
--check-only stops after the loss check (the test suite: PyTorch's autograd and Adam as an independent
implementation of the C++ forward pass, gradients and optimiser).
"""
import argparse
import copy
import json
import pathlib
import statistics
import sys
import time

import numpy as np
import torch
import torch.nn.functional as F
from torch import nn


class SetQNetwork(nn.Module):
    """Q(s, i) for every item i of a set: a per-item encoder, with architecture "attention" one residual
    single-head self-attention layer over the items (nn.MultiheadAttention, no biases), a context from the
    set's mean and max, a per-item scorer on [h_i ; c]."""

    def __init__(self, architecture, item_features, global_features, encoder_width, context_width, scorer_width):
        super().__init__()
        self.encoder1 = nn.Linear(item_features, encoder_width)
        self.encoder2 = nn.Linear(encoder_width, encoder_width)
        self.attention = (nn.MultiheadAttention(encoder_width, 1, bias=False, batch_first=True)
                          if architecture == "attention" else None)
        self.context = nn.Linear(2 * encoder_width + global_features, context_width)
        self.scorer1 = nn.Linear(encoder_width + context_width, scorer_width)
        self.scorer2 = nn.Linear(scorer_width, scorer_width)
        self.out = nn.Linear(scorer_width, 1)

    def forward(self, items, mask, globals_):
        """items [B, n, F], mask [B, n] (True for a real item), globals_ [B, G] -> Q [B, n], -inf at padding.
        An empty set's row is not a number; the caller never uses it."""
        h = F.relu(self.encoder2(F.relu(self.encoder1(items))))
        if self.attention is not None:
            h = h + self.attention(h, h, h, key_padding_mask=~mask, need_weights=False)[0]
        m = mask.unsqueeze(-1)
        mean = (h * m).sum(1) / m.sum(1).clamp(min=1)
        largest = h.masked_fill(~m, float("-inf")).amax(1)
        c = F.relu(self.context(torch.cat([mean, largest, globals_], -1)))
        z = torch.cat([h, c.unsqueeze(1).expand(-1, h.shape[1], -1)], -1)
        q = self.out(F.relu(self.scorer2(F.relu(self.scorer1(z))))).squeeze(-1)
        return q.masked_fill(~mask, float("-inf"))


# The C++ blocks (row-major out x in, as nn.Linear stores them) -> this module's parameters. The attention
# block stacks Wq, Wk and Wv as nn.MultiheadAttention's in_proj_weight does.
PARAMETERS = {
    "encoder.1.weight": "encoder1.weight", "encoder.1.bias": "encoder1.bias",
    "encoder.2.weight": "encoder2.weight", "encoder.2.bias": "encoder2.bias",
    "attention.qkv.weight": "attention.in_proj_weight", "attention.out.weight": "attention.out_proj.weight",
    "context.weight": "context.weight", "context.bias": "context.bias",
    "scorer.1.weight": "scorer1.weight", "scorer.1.bias": "scorer1.bias",
    "scorer.2.weight": "scorer2.weight", "scorer.2.bias": "scorer2.bias",
    "scorer.out.weight": "out.weight", "scorer.out.bias": "out.bias",
}


def load(path):
    settings = json.loads(pathlib.Path(path).read_text())
    raw = pathlib.Path(path).with_suffix(".bin").read_bytes()
    arrays = {a["name"]: np.frombuffer(raw, dtype=a["dtype"], count=a["count"], offset=a["offset"])
              for a in settings["arrays"]}
    return settings, arrays


def padded_sets(arrays, prefix, item_features, global_features):
    """(items [B, n_max, F], mask [B, n_max], globals [B, G], nonempty [B]) from the concatenated layout."""
    offsets = arrays[prefix + "offsets"]
    items = arrays[prefix + "items"].reshape(-1, item_features)
    sizes = np.diff(offsets)
    batch, n_max = len(sizes), max(int(sizes.max()), 1)
    padded = np.zeros((batch, n_max, item_features), dtype=np.float32)
    mask = np.zeros((batch, n_max), dtype=bool)
    for b in range(batch):
        padded[b, : sizes[b]] = items[offsets[b]: offsets[b + 1]]
        mask[b, : sizes[b]] = True
    globals_ = arrays[prefix + "globals"].reshape(batch, global_features)
    return (torch.from_numpy(padded), torch.from_numpy(mask), torch.from_numpy(globals_.copy()),
            torch.from_numpy(sizes > 0))


def batches(settings, arrays):
    f, g = settings["item_features"], settings["global_features"]
    result = []
    for k in range(settings["batch_count"]):
        p = f"batch{k}."
        s = padded_sets(arrays, p + "state.", f, g)
        s_next = padded_sets(arrays, p + "next.", f, g)
        result.append({
            "state": s[:3], "next": s_next[:3], "next_nonempty": s_next[3],
            "actions": torch.from_numpy(arrays[p + "actions"].astype(np.int64)).unsqueeze(1),
            "rewards": torch.from_numpy(arrays[p + "rewards"].copy()),
            "discounts": torch.from_numpy(arrays[p + "discounts"].copy()),
        })
    return result


def build(settings, arrays):
    online = SetQNetwork(settings["architecture"], settings["item_features"], settings["global_features"],
                         settings["encoder_width"], settings["context_width"], settings["scorer_width"])
    parameters = arrays["parameters"]
    state = {}
    for block in settings["blocks"]:
        values = parameters[block["offset"]: block["offset"] + block["rows"] * block["cols"]]
        shape = (block["rows"], block["cols"]) if block["name"].endswith("weight") else (block["rows"],)
        state[PARAMETERS[block["name"]]] = torch.from_numpy(values.reshape(shape).copy())
    online.load_state_dict(state)  # strict: every parameter of the module from a C++ block
    target = copy.deepcopy(online)
    for p in target.parameters():
        p.requires_grad_(False)
    optimizer = torch.optim.Adam(online.parameters(), lr=settings["learning_rate"],
                                 betas=(settings["beta1"], settings["beta2"]), eps=settings["epsilon"])
    return online, target, optimizer


def make_step(settings, online, target, optimizer):
    delta, max_norm = settings["huber_delta"], settings["max_gradient_norm"]

    def step(batch):
        q = online(*batch["state"]).gather(1, batch["actions"]).squeeze(1)
        with torch.no_grad():
            best = online(*batch["next"]).argmax(1, keepdim=True)  # Double DQN: the online network picks
            q_next = target(*batch["next"]).gather(1, best).squeeze(1)  # the target network values
            q_next = torch.where(batch["next_nonempty"], q_next, torch.zeros_like(q_next))
            y = batch["rewards"] + batch["discounts"] * q_next
        loss = F.huber_loss(q, y, delta=delta)
        optimizer.zero_grad(set_to_none=True)
        loss.backward()
        torch.nn.utils.clip_grad_norm_(online.parameters(), max_norm)
        optimizer.step()
        return loss

    return step


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("inputs")
    parser.add_argument("--threads", type=int, default=0, help="torch.set_num_threads (0: PyTorch's default)")
    parser.add_argument("--configuration", default="", help="a label for the report (the BLAS, the threads)")
    parser.add_argument("--check-only", action="store_true", help="the loss check alone, nothing timed")
    args = parser.parse_args()
    if args.threads > 0:
        torch.set_num_threads(args.threads)
    settings, arrays = load(args.inputs)
    data = batches(settings, arrays)
    online, target, optimizer = build(settings, arrays)
    step = make_step(settings, online, target, optimizer)

    # The same network on the same batches: its first losses must be the C++ ones (float rounding apart).
    expected = settings["first_losses"]
    got = [step(data[k]).item() for k in range(len(expected))]
    worst = max(abs(a - b) / max(abs(b), 1e-6) for a, b in zip(got, expected))
    print(f"ddqn_torch.py: {settings['network']}, n = {settings['n']}: first losses PyTorch {['%.7g' % x for x in got]}, "
          f"C++ {['%.7g' % x for x in expected]}: largest relative difference {worst:.2e}", file=sys.stderr)
    if worst > 1e-4:
        sys.exit(f"ddqn_torch.py: the first losses differ from the C++ ones by {worst:.2e} (> 1e-4): "
                 "not the same network or batches; nothing timed")
    if args.check_only:
        return

    count = settings["batch_count"]
    done = len(expected)
    for _ in range(settings["warmup_steps"]):
        step(data[done % count])
        done += 1
    rates = []
    for _ in range(settings["repetitions"]):
        start = time.perf_counter()
        for _ in range(settings["steps_per_repetition"]):
            step(data[done % count])
            done += 1
        rates.append(settings["steps_per_repetition"] / (time.perf_counter() - start))
    print(json.dumps({
        "network": settings["network"], "n": settings["n"], "steps_per_s": statistics.median(rates), "repetitions": rates,
        "threads": torch.get_num_threads(), "configuration": args.configuration, "first_losses": got, "largest_relative_loss_difference": worst,
        "torch": torch.__version__,
    }))


if __name__ == "__main__":
    main()
