"""Training loop for the HOOV networks (reference and recurrent-memory) on out-of-view windows.

* Data: :class:`hoov_edge.data.dataset.WindowSet` (torch-free, cached); the training split by body id,
  validation on held-out bodies (the ``val`` split).
* Batches: windows grouped by length (shuffled, then sorted inside pools of ``pool`` batches) up to a
  token budget, cropped to ``max_tokens`` from the hand-off on, padded at the end (exact for these causal
  networks) and masked in the loss.
* Loss: L1 on the position (m) plus ``rot_weight`` x L1 on the 6D rotation, averaged over real tokens;
  with a teacher (``distill``) + ``distill_weight`` x L1 between the student's and the teacher's poses.
* RMT: backpropagation through all segments of a window (``detach_every`` truncates), initialised from a
  reference checkpoint (``init_from``).
* Optimiser: Adam (``lr``; the paper's 1e-4, higher for short runs), linear warm-up, cosine decay to
  ``lr_final_frac`` over the run (steps, or wall-clock minutes), gradient clipping.
* Checkpoints (``out``): the weights in the safetensors format of :mod:`hoov_edge.model.checkpoint`;
  the optimiser / step / schedule state next to it (``<out>.trainstate.pt``, ``torch.save`` of tensors and
  plain containers only, read back with ``torch.load(weights_only=True)``) for ``resume``.
* Weight averaging (``ema``): an exponential moving average of the weights (decay ramped up as
  ``min(ema, (1 + k) / (10 + k))`` at optimiser step k) is what gets validated and written to
  ``out``; the raw weights travel in the training state for ``resume``. It smooths the last steps' noise
  out of the shipped weights.
* Deterministic for a seed (the batch order is a pure function of (seed, epoch); torch seeded; 1 thread in
  tests). CPU by default, CUDA when asked; multi-GPU through ``torchrun`` (DistributedDataParallel, the
  process group from the environment when WORLD_SIZE > 1; each rank takes every world-th batch).
"""

from __future__ import annotations

import copy
import dataclasses
import json
import math
import os
import platform
import sys
import time
from collections.abc import Callable, Iterator, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import torch
from torch import Tensor

from hoov_edge._types import JSONValue
from hoov_edge.data.dataset import STEP, WindowSet, normalisation_stats
from hoov_edge.model import build_network, count_parameters, rmt_from_reference
from hoov_edge.model.checkpoint import CheckpointError, load_checkpoint, save_checkpoint
from hoov_edge.model.config import HoovConfig
from hoov_edge.model.layers import HoovBase

TRAINSTATE_VERSION = 1


def model_config(preset: str, variant: str) -> HoovConfig:
    """'paper' (d 256, ff 2048, 8 heads, 2 layers), 'small' (d 128) or 'tiny' (tests)."""
    if preset == "paper":
        return HoovConfig.paper(variant)
    if preset == "small":
        return HoovConfig(
            variant=variant,
            conv_channels=(32, 32, 64, 64, 128, 128),
            d_model=128,
            n_heads=4,
            ff=512,
            rnn_hidden=128,
            head_hidden=256,
        )
    if preset == "tiny":
        return HoovConfig.tiny(variant)
    raise ValueError(f"unknown model config {preset!r} (paper, small, tiny)")


@dataclass
class TrainConfig:
    model: str = "paper"  # paper | small | tiny (ignored with init_from / resume)
    variant: str = "reference"  # reference | rmt
    seed: int = 0
    steps: int | None = None  # stop after this many optimiser steps ...
    minutes: float | None = None  # ... or after this much wall-clock time (one of them)
    lr: float = 3e-4
    lr_final_frac: float = 0.1
    warmup_steps: int = 50
    weight_decay: float = 0.0
    grad_clip: float = 1.0
    batch_tokens: int = 2048  # padded tokens per batch (per rank)
    max_batch: int = 32  # windows per batch at most
    max_tokens: int = 512  # crop windows to this many tokens from the hand-off (~9.6 s)
    pool: int = 32  # batches per length-sorting pool
    rot_weight: float = 1.0
    distill_weight: float = 0.5
    detach_every: int | None = None  # RMT: truncate BPTT every k segments (None = full BPTT)
    dropout: float | None = None  # override the network's dropout
    val_every_s: float = 180.0  # validation (and checkpoint) interval in seconds ...
    val_every_steps: int | None = None  # ... or in steps
    val_max_windows: int = 300
    kinematic_prior: bool = False  # residual on the kinematic prior (converts an init network without it)
    forearm_m: float = 0.26  # the prior's forearm length (m), for a network converted here
    keep_best: bool = False  # also keep <out>.best.safetensors: the best validation so far (init included)
    ema: float | None = None  # weight-average decay per step (e.g. 0.998); None: ship the raw weights
    rmt_segment: int | None = None  # RMT segment tokens for a fresh or reference-initialised RMT (config)
    rmt_memory: int | None = None  # RMT memory tokens, likewise (None: the preset's)
    device: str = "cpu"
    threads: int | None = None
    progress: bool = True
    notes: dict[str, object] = field(default_factory=dict)

    def validate(self) -> None:
        if (self.steps is None) == (self.minutes is None):
            raise ValueError("give exactly one of steps / minutes")
        if self.steps is not None and self.steps < 1:
            raise ValueError("steps must be >= 1")
        if self.minutes is not None and not self.minutes > 0:
            raise ValueError("minutes must be > 0")
        if self.variant not in ("reference", "rmt"):
            raise ValueError(f"variant must be reference or rmt, got {self.variant!r}")
        if not (self.lr > 0 and self.batch_tokens >= 1 and self.max_tokens >= 1 and self.max_batch >= 1):
            raise ValueError("lr, batch_tokens, max_tokens and max_batch must be positive")
        if self.ema is not None and not 0.0 < self.ema < 1.0:
            raise ValueError(f"ema must be in (0, 1), got {self.ema!r}")
        for name in ("rmt_segment", "rmt_memory"):
            v = getattr(self, name)
            if v is not None and (self.variant != "rmt" or v < 1):
                raise ValueError(f"{name} needs variant rmt and a value >= 1, got {v!r}")

    def rmt_changes(self) -> dict[str, int]:
        """The RMT sizes this run sets (empty: the preset's or the init checkpoint's)."""
        out = {"rmt_segment": self.rmt_segment, "rmt_memory": self.rmt_memory}
        return {k: int(v) for k, v in out.items() if v is not None}


# ------------------------------------------------------------------------------------------ batching
def epoch_batches(
    n_tokens: np.ndarray, seed: int, epoch: int, batch_tokens: int, max_tokens: int, max_batch: int, pool: int
) -> list[np.ndarray]:
    """The batches (window indices) of one epoch: a pure function of its arguments."""
    rng = np.random.default_rng([int(seed), int(epoch), 0xBA7C])
    order = rng.permutation(len(n_tokens))
    k = np.minimum(n_tokens, max_tokens)
    batches: list[np.ndarray] = []
    approx = max(1, batch_tokens // max(1, int(np.median(k)) if len(k) else 1))
    chunk = max(1, pool * approx)
    for c in range(0, len(order), chunk):
        part = order[c : c + chunk]
        part = part[np.argsort(-k[part], kind="stable")]
        i = 0
        while i < len(part):
            kmax = int(k[part[i]])
            b = int(min(max_batch, max(1, batch_tokens // max(kmax, 1))))
            batches.append(part[i : i + b])
            i += b
    perm = rng.permutation(len(batches))
    return [batches[j] for j in perm]


def make_batch(ws: WindowSet, idx: np.ndarray, max_tokens: int) -> tuple[Tensor, Tensor, Tensor, Tensor]:
    """(x (B, 8K, 21), s (B, 5, 18), y (B, K, 9), mask (B, K)) of windows ``idx`` cropped to max_tokens."""
    k = np.minimum(ws.n_tokens[idx], max_tokens)
    kmax = int(k.max())
    b = len(idx)
    x = np.zeros((b, kmax * STEP, ws.x.shape[1]), np.float32)
    y = np.zeros((b, kmax, 9), np.float32)
    mask = np.zeros((b, kmax), np.float32)
    for r, (w, kk) in enumerate(zip(idx.tolist(), k.tolist(), strict=True)):
        xs, ys = int(ws.x_off[w]), int(ws.y_off[w])
        x[r, : kk * STEP] = ws.x[xs : xs + kk * STEP]
        y[r, :kk] = ws.y[ys : ys + kk]
        mask[r, :kk] = 1.0
    return torch.from_numpy(x), torch.from_numpy(ws.s[idx]), torch.from_numpy(y), torch.from_numpy(mask)


def pose_l1(pred: Tensor, target: Tensor, mask: Tensor, rot_weight: float) -> tuple[Tensor, Tensor, Tensor]:
    """(loss, position L1 (m), rotation L1) averaged over masked tokens and components."""
    n = mask.sum().clamp_min(1.0)
    d = (pred - target).abs() * mask[..., None]
    lp = d[..., :3].sum() / (3 * n)
    lr = d[..., 3:].sum() / (6 * n)
    return lp + rot_weight * lr, lp, lr


# ---------------------------------------------------------------------------------------- the loop
@dataclass
class TrainResult:
    net: HoovBase
    steps: int
    seconds: float
    history: list[dict[str, object]]
    header: dict[str, object] | None


class _Dist:
    """DistributedDataParallel context (world size 1 when not distributed)."""

    def __init__(self, enabled: bool | None, device: str) -> None:
        import torch.distributed as dist

        self.dist = dist
        world = int(os.environ.get("WORLD_SIZE", "1"))
        self.enabled = bool(enabled) if enabled is not None else world > 1
        self.owns = False
        if self.enabled and not dist.is_initialized():
            backend = "nccl" if device.startswith("cuda") else "gloo"
            dist.init_process_group(backend=backend)
            self.owns = True
        self.rank = dist.get_rank() if self.enabled else 0
        self.world = dist.get_world_size() if self.enabled else 1

    @property
    def main(self) -> bool:
        return self.rank == 0

    def any_flag(self, flag: bool, device: torch.device) -> bool:
        if not self.enabled:
            return flag
        t = torch.tensor([1.0 if flag else 0.0], device=device)
        self.dist.all_reduce(t)
        return bool(t.item() > 0)

    def close(self) -> None:
        if self.owns:
            self.dist.destroy_process_group()


def trainstate_path(out: str | os.PathLike[str]) -> Path:
    return Path(str(out) + ".trainstate.pt")


def _lr_at(cfg: TrainConfig, step: int, frac: float) -> float:
    warm = min(1.0, (step + 1) / max(1, cfg.warmup_steps))
    cos = cfg.lr_final_frac + (1 - cfg.lr_final_frac) * 0.5 * (1 + math.cos(math.pi * min(1.0, frac)))
    return cfg.lr * warm * cos


def _hardware() -> dict[str, object]:
    info: dict[str, object] = {
        "machine": platform.machine(),
        "processor": platform.processor() or platform.machine(),
        "cpu_count": os.cpu_count(),
        "torch_threads": torch.get_num_threads(),
        "torch": torch.__version__,
        "python": platform.python_version(),
    }
    if torch.cuda.is_available():
        info["cuda_device"] = torch.cuda.get_device_name(0)
    return info


def build_net(cfg: TrainConfig, train: WindowSet) -> tuple[HoovBase, dict[str, object]]:
    """Fresh network with normalisation from the training windows, or initialised from ``init_from``."""
    base = model_config(cfg.model, cfg.variant).replace(**cfg.rmt_changes())
    if cfg.dropout is not None:
        base = base.replace(dropout=cfg.dropout)
    torch.manual_seed(cfg.seed)
    net = build_network(base)
    stats = normalisation_stats(train)
    net.set_normalisation(**stats)
    return net, {"normalisation_from": f"{len(train)} training windows"}


def residual_stats(net: HoovBase, ws: WindowSet) -> tuple[np.ndarray, np.ndarray]:
    """Mean / std over every token of ``ws`` of the residual target ``y - prior`` of ``net``'s kinematic
    prior (the prior computed from the raw X / S exactly as the network does, float64)."""
    from hoov_edge.model.layers import X_WRIST_ROT, kinematic_elbow, kinematic_prior_poses

    if len(ws) == 0:
        raise ValueError("no windows to compute the residual statistics from")
    n_tok = np.asarray(ws.n_tokens, np.int64)
    win = np.repeat(np.arange(len(ws)), n_tok)
    j = np.arange(int(n_tok.sum())) - np.repeat(np.cumsum(n_tok) - n_tok, n_tok)
    xi = np.asarray(ws.x_off, np.int64)[win] + STEP * j + STEP - 1
    yi = np.asarray(ws.y_off, np.int64)[win] + j
    s = torch.from_numpy(np.asarray(ws.s, np.float64))
    elbow = kinematic_elbow(s, net.cfg.forearm_m)[torch.from_numpy(win)]  # (N, 3)
    rot6 = torch.from_numpy(np.asarray(ws.x[xi, X_WRIST_ROT], np.float64))
    prior = kinematic_prior_poses(elbow, rot6[:, None, :], net.cfg.forearm_m)[:, 0].numpy()
    r = np.asarray(ws.y[yi], np.float64) - prior
    m, sd = r.mean(axis=0), r.std(axis=0)
    sd = np.maximum(sd, max(1e-6, 1e-3 * float(sd.max())))
    return m.astype(np.float32), sd.astype(np.float32)


def enable_kinematic_prior(
    net: HoovBase, ws: WindowSet, forearm_m: float
) -> tuple[HoovBase, dict[str, object]]:
    """A copy of ``net`` with ``cfg.kinematic_prior`` on that outputs exactly the prior: every weight copied,
    the last Linear of both heads zeroed (weights; bias ``-y_mean / y_std``, so the residual is 0) and
    ``y_mean`` / ``y_std`` recomputed for the residual targets of ``ws``."""
    cfg = net.cfg.replace(kinematic_prior=True, forearm_m=float(forearm_m))
    new = build_network(cfg)
    new.load_state_dict(net.state_dict(), strict=True)
    ym, ys = residual_stats(new, ws)
    new.set_normalisation(y_mean=ym, y_std=ys)
    with torch.no_grad():
        for head, sl in ((new.pos_head, slice(0, 3)), (new.rot_head, slice(3, 9))):
            last = head.linears[-1]
            last.weight.zero_()
            last.bias.copy_(-new.y_mean[sl] / new.y_std[sl])
    info: dict[str, object] = {
        "kinematic_prior": f"enabled here: forearm {forearm_m} m, last head layers zeroed, "
        f"y_mean/y_std of the residual targets over {len(ws)} training windows"
    }
    return new, info


def net_from_init(
    path: str, variant: str, dropout: float | None, rmt: dict[str, int] | None = None
) -> tuple[HoovBase, dict[str, object]]:
    """The network to start from: the checkpoint's own, or (variant rmt from a reference checkpoint) an
    RMT with its shared weights, sized by ``rmt`` (``rmt_segment`` / ``rmt_memory``) where given."""
    src, meta = load_checkpoint(path)
    info = {
        "init_from": str(path),
        "init_from_sha256": meta["weights_sha256"],
        "init_variant": src.cfg.variant,
    }
    if variant == "rmt" and src.cfg.variant == "reference":
        net = rmt_from_reference(src, src.cfg.replace(variant="rmt", **(rmt or {})))
    elif rmt and any(getattr(src.cfg, k) != v for k, v in rmt.items()):
        raise CheckpointError(
            f"{path}: an RMT checkpoint keeps its sizes (segment {src.cfg.rmt_segment}, memory "
            f"{src.cfg.rmt_memory}); --rmt-segment / --rmt-memory resize only an RMT made from a reference"
        )
    elif variant == src.cfg.variant:
        net = src
    else:
        raise CheckpointError(
            f"{path}: cannot initialise a {variant} network from a {src.cfg.variant} checkpoint"
        )
    if dropout is not None:
        cfgd = net.cfg.replace(dropout=dropout)
        new = build_network(cfgd)
        new.load_state_dict(net.state_dict())
        net = new
    return net, info


def validate(
    net: torch.nn.Module, ws: WindowSet, device: torch.device, max_windows: int, max_tokens: int = 2048
) -> dict[str, float]:
    """Mean position error (cm), rotation error (deg) and loss on (up to) ``max_windows`` windows."""
    from hoov_edge.evaluate.metrics import summarize, token_errors
    from hoov_edge.evaluate.runner import TorchPredictor

    if len(ws) == 0:
        return {}
    sub = ws.subset(np.arange(min(len(ws), max_windows)))
    was = net.training
    pred = TorchPredictor(net, device=str(device), max_batch_tokens=4096)
    preds = pred.predict_many(sub)
    net.train(was)
    r = summarize(token_errors(sub, preds))
    return {"val_pos_cm": float(r["pos_mean_cm"]), "val_rot_deg": float(r["rot_mean_deg"])}


def best_criterion(rec: Mapping[str, object]) -> float | None:
    """What ``keep_best`` minimises in one validation record: ``val_pos_cm``, or with an extra validation
    set the mean of ``val_pos_cm`` and ``extra_pos_cm`` (whichever of them the record has)."""
    vals = [float(v) for k in ("val_pos_cm", "extra_pos_cm") if isinstance(v := rec.get(k), (int, float))]
    return sum(vals) / len(vals) if vals else None


def train(
    cfg: TrainConfig,
    train_ws: WindowSet,
    val_ws: WindowSet | None,
    out: str | os.PathLike[str] | None,
    *,
    init_from: str | None = None,
    distill: str | None = None,
    resume: bool = False,
    provenance: dict[str, object] | None = None,
    ddp: bool | None = None,
    log: Callable[[str], None] | None = None,
    pause_after: int | None = None,
    val_extra: WindowSet | None = None,
) -> TrainResult:
    """Train a network on ``train_ws`` (validating on ``val_ws``) and write it to ``out``.

    ``val_extra`` (e.g. real recordings) is validated beside ``val_ws`` at every validation, logged as
    ``extra_pos_cm`` / ``extra_rot_deg``; with it, ``keep_best`` keeps the lowest mean of ``val_pos_cm``
    and ``extra_pos_cm`` (:func:`best_criterion`), so neither set alone chooses the checkpoint.

    ``pause_after=k`` stops after k steps of this call (as an interruption would, with the schedule of
    the whole run), saving the state that ``resume=True`` continues from.
    """
    cfg.validate()
    if len(train_ws) == 0:
        raise ValueError("no training windows (empty data, or no out-of-view interval in the train split)")
    if cfg.threads:
        torch.set_num_threads(cfg.threads)
    device = torch.device(cfg.device)
    if device.type == "cuda" and not torch.cuda.is_available():
        raise RuntimeError("--device cuda but CUDA is not available")
    dctx = _Dist(ddp, cfg.device)
    if dctx.enabled and device.type == "cuda":
        device = torch.device("cuda", int(os.environ.get("LOCAL_RANK", "0")))
        torch.cuda.set_device(device)
    say = log if log is not None else (lambda m: print(m, file=sys.stderr, flush=True))
    if not dctx.main:
        say = lambda m: None  # noqa: E731
    out_p = Path(out) if out is not None else None
    state_p = trainstate_path(out_p) if out_p is not None else None

    torch.manual_seed(cfg.seed)
    start_step, elapsed0, history = 0, 0.0, []
    init_info: dict[str, object] = {}
    saved: dict[str, Any] | None = None
    if resume:
        if out_p is None or state_p is None or not out_p.is_file() or not state_p.is_file():
            raise FileNotFoundError(f"resume: {out_p} and {state_p} must both exist")
        net, meta = load_checkpoint(out_p)
        try:
            saved = torch.load(state_p, map_location="cpu", weights_only=True)
        except Exception as exc:  # pickle / zip errors of a damaged file
            raise CheckpointError(f"{state_p}: cannot read the training state ({exc})") from exc
        if not isinstance(saved, dict) or saved.get("version") != TRAINSTATE_VERSION:
            raise CheckpointError(
                f"{state_p}: not a hoov-edge training state of version {TRAINSTATE_VERSION}"
            )
        if saved.get("weights_sha256") != meta["weights_sha256"]:
            raise CheckpointError(f"{state_p}: belongs to another checkpoint than {out_p}")
        start_step, elapsed0 = int(saved["step"]), float(saved["elapsed"])
        history = json.loads(saved["history"])
        init_info = json.loads(saved["init_info"])
    elif init_from:
        net, init_info = net_from_init(init_from, cfg.variant, cfg.dropout, cfg.rmt_changes())
    else:
        net, init_info = build_net(cfg, train_ws)
    if net.cfg.variant != cfg.variant:
        raise CheckpointError(f"network variant {net.cfg.variant} != requested {cfg.variant}")
    if cfg.kinematic_prior and not net.cfg.kinematic_prior and not resume:
        net, kp_info = enable_kinematic_prior(net, train_ws, cfg.forearm_m)
        init_info.update(kp_info)
    teacher = None
    if distill:
        teacher, tmeta = load_checkpoint(distill)
        teacher = teacher.to(device).eval()
        for p in teacher.parameters():
            p.requires_grad_(False)
        init_info["distill_from"] = str(distill)
        init_info["distill_sha256"] = tmeta["weights_sha256"]
    net = net.to(device).train()
    # the weights that are validated, saved and returned: the average with ``ema``, else the raw ones
    shipped: HoovBase = net
    if cfg.ema is not None:
        shipped = copy.deepcopy(net).eval()
        for p in shipped.parameters():
            p.requires_grad_(False)
        if resume:
            assert saved is not None
            if "raw_weights" not in saved:
                raise CheckpointError(f"{state_p}: this run was not trained with ema; resume it without")
            net.load_state_dict(saved["raw_weights"])  # `net` came from the checkpoint: the average
    elif resume and saved is not None and "raw_weights" in saved:
        raise CheckpointError(f"{state_p}: this run was trained with ema; resume it with the same ema")
    # (averaged, raw) parameter lists, and the buffers (normalisation), which are copied, not averaged
    ema_pairs = (list(shipped.parameters()), list(net.parameters())) if cfg.ema is not None else None
    ema_buffers = list(zip(shipped.buffers(), net.buffers(), strict=True)) if cfg.ema is not None else []
    model: torch.nn.Module = net
    if dctx.enabled:
        from torch.nn.parallel import DistributedDataParallel as DDP

        model = DDP(net, device_ids=[device.index] if device.type == "cuda" else None)
    opt = torch.optim.Adam(net.parameters(), lr=cfg.lr, weight_decay=cfg.weight_decay)
    if saved is not None:
        opt.load_state_dict(saved["optimizer"])
        if "torch_rng" in saved:
            torch.set_rng_state(saved["torch_rng"])

    n_tok = train_ws.n_tokens
    say(
        f"train: {cfg.variant} ({count_parameters(net):,} parameters) on {len(train_ws)} windows "
        f"({train_ws.total_tokens * STEP / net.cfg.sample_rate / 60:.1f} min out of view), "
        f"val {0 if val_ws is None else len(val_ws)} windows, device {device}, world {dctx.world}"
    )
    t_start = time.monotonic()
    step = start_step
    bar = None
    if cfg.progress and dctx.main:
        from tqdm import tqdm

        bar = tqdm(
            total=cfg.steps, initial=step, unit="step", mininterval=2.0, file=sys.stderr, dynamic_ncols=True
        )

    def batches() -> Iterator[tuple[int, np.ndarray]]:
        # a pure function of (seed, epoch): resuming skips to the same batch an uninterrupted run would see
        epoch, need = 0, start_step
        while True:
            eb = epoch_batches(
                n_tok, cfg.seed, epoch, cfg.batch_tokens, cfg.max_tokens, cfg.max_batch, cfg.pool
            )
            per_epoch = len(eb) // dctx.world  # steps per epoch (each step takes world batches)
            if per_epoch == 0:
                raise ValueError(f"fewer batches per epoch ({len(eb)}) than ranks ({dctx.world})")
            if need >= per_epoch:
                need -= per_epoch
                epoch += 1
                continue
            for j in range(need, per_epoch):
                yield epoch, eb[j * dctx.world + dctx.rank]
            need = 0
            epoch += 1

    def elapsed() -> float:
        return elapsed0 + time.monotonic() - t_start

    def frac() -> float:
        if cfg.steps is not None:
            return step / cfg.steps
        return elapsed() / (60.0 * float(cfg.minutes))  # type: ignore[arg-type]

    def save(final: bool) -> dict[str, object] | None:
        if out_p is None or not dctx.main:
            return None
        prov = dict(provenance or {})
        prov.update(
            train_config=dataclasses.asdict(cfg),
            steps=step,
            train_seconds=round(elapsed(), 1),
            hardware=_hardware(),
            train_windows=len(train_ws),
            train_out_of_view_minutes=round(train_ws.total_tokens * STEP / net.cfg.sample_rate / 60, 2),
            val_windows=0 if val_ws is None else len(val_ws),
            extra_val_windows=0 if val_extra is None else len(val_extra),
            history=history[-200:],
            final=final and (cfg.steps is None or step >= cfg.steps),
            **init_info,
        )
        out_p.parent.mkdir(parents=True, exist_ok=True)
        was = shipped.training
        shipped.eval()
        header = save_checkpoint(out_p, shipped, provenance=_jsonable(prov), scores={})
        shipped.train(was)
        tmp = state_p.with_name(state_p.name + ".tmp")  # type: ignore[union-attr]
        extra = {"raw_weights": net.state_dict()} if shipped is not net else {}
        torch.save(
            {
                **extra,
                "version": TRAINSTATE_VERSION,
                "step": step,
                "elapsed": elapsed(),
                "optimizer": opt.state_dict(),
                "torch_rng": torch.get_rng_state(),
                "weights_sha256": header["weights_sha256"],
                "history": json.dumps(_jsonable(history)),
                "init_info": json.dumps(_jsonable(init_info)),
                "train_config": json.dumps(dataclasses.asdict(cfg)),
            },
            tmp,
        )
        os.replace(tmp, state_p)  # type: ignore[arg-type]
        return header

    best_p = out_p.with_name(out_p.stem + ".best" + out_p.suffix) if out_p is not None else None
    best = {"criterion": math.inf}  # the lowest best_criterion so far
    for rec0 in history:
        if (c0 := best_criterion(rec0)) is not None:
            best["criterion"] = min(best["criterion"], c0)

    def keep_if_best(rec: Mapping[str, float]) -> None:
        if not (cfg.keep_best and best_p is not None and out_p is not None and dctx.main):
            return
        v = best_criterion(rec)
        if v is not None and v < best["criterion"]:
            best["criterion"] = v
            import shutil

            shutil.copyfile(out_p, best_p)
            say(f"  best so far (val {v:.3f} cm) -> {best_p}")

    def validations() -> dict[str, float]:
        out: dict[str, float] = {}
        if not dctx.main:
            return out
        if val_ws is not None and len(val_ws):
            out.update(validate(shipped, val_ws, device, cfg.val_max_windows))
        if val_extra is not None and len(val_extra):
            r = validate(shipped, val_extra, device, cfg.val_max_windows)
            out.update(extra_pos_cm=r["val_pos_cm"], extra_rot_deg=r["val_rot_deg"])
        return out

    has_val = (val_ws is not None and len(val_ws) > 0) or (val_extra is not None and len(val_extra) > 0)
    if cfg.keep_best and step == 0 and has_val and dctx.main:
        rec = {"step": 0, "t": 0.0, **validations()}
        history.append(rec)
        say(
            "  init "
            + " ".join(f"{k}={v:.4g}" if isinstance(v, float) else f"{k}={v}" for k, v in rec.items())
        )
        save(final=False)
        keep_if_best(rec)

    last_val_t, last_val_step = time.monotonic(), step
    run_l = run_p = run_r = 0.0
    run_n = 0
    header = None
    it = batches()
    while True:
        done = step >= cfg.steps if cfg.steps is not None else elapsed() >= 60.0 * float(cfg.minutes)  # type: ignore[arg-type]
        if pause_after is not None and step - start_step >= pause_after:
            done = True
        if dctx.any_flag(done, device):
            break
        _, idx = next(it)
        x, s, y, mask = (t.to(device) for t in make_batch(train_ws, idx, cfg.max_tokens))
        for g in opt.param_groups:
            g["lr"] = _lr_at(cfg, step, frac())
        if cfg.variant == "rmt" and cfg.detach_every is not None:
            pred = model(x, s, detach_every=cfg.detach_every)
        else:
            pred = model(x, s)
        loss, lp, lr_ = pose_l1(pred, y, mask, cfg.rot_weight)
        if teacher is not None:
            with torch.no_grad():
                tp = teacher(x, s)
            n = mask.sum().clamp_min(1.0)
            ld = ((pred - tp).abs() * mask[..., None]).sum() / (9 * n)
            loss = loss + cfg.distill_weight * ld
        opt.zero_grad(set_to_none=True)
        loss.backward()
        if cfg.grad_clip > 0:
            torch.nn.utils.clip_grad_norm_(net.parameters(), cfg.grad_clip)
        opt.step()
        step += 1
        if ema_pairs is not None:
            with torch.no_grad():
                d = min(float(cfg.ema), (1.0 + step) / (10.0 + step))  # type: ignore[arg-type]
                torch._foreach_lerp_(ema_pairs[0], ema_pairs[1], 1.0 - d)
                for b_avg, b_raw in ema_buffers:
                    b_avg.copy_(b_raw)
        if not torch.isfinite(loss):
            raise FloatingPointError(f"loss is not finite at step {step}")
        run_l, run_p, run_r = (
            run_l + float(loss.detach()),
            run_p + float(lp.detach()),
            run_r + float(lr_.detach()),
        )
        run_n += 1
        if bar is not None:
            bar.update(1)
            if run_n:
                bar.set_postfix(
                    loss=f"{run_l / run_n:.4f}",
                    pos_cm=f"{100 * run_p / run_n:.1f}",
                    rot=f"{run_r / run_n:.3f}",
                )
        due = (
            step - last_val_step >= cfg.val_every_steps
            if cfg.val_every_steps
            else time.monotonic() - last_val_t >= cfg.val_every_s
        )
        if dctx.any_flag(due, device):
            rec = {"step": step, "t": round(elapsed(), 1), "lr": opt.param_groups[0]["lr"]}
            if run_n:
                rec.update(
                    loss=run_l / run_n, train_pos_l1_cm=100 * run_p / run_n, train_rot_l1=run_r / run_n
                )
            rec.update(validations())
            history.append(rec)
            say(
                "  "
                + " ".join(f"{k}={v:.4g}" if isinstance(v, float) else f"{k}={v}" for k, v in rec.items())
            )
            run_l = run_p = run_r = 0.0
            run_n = 0
            header = save(final=False) or header
            keep_if_best(rec)
            last_val_t, last_val_step = time.monotonic(), step
    if bar is not None:
        bar.close()
    rec = {"step": step, "t": round(elapsed(), 1)}
    if run_n:
        rec.update(loss=run_l / run_n, train_pos_l1_cm=100 * run_p / run_n, train_rot_l1=run_r / run_n)
    rec.update(validations())
    history.append(rec)
    say("  final " + " ".join(f"{k}={v:.4g}" if isinstance(v, float) else f"{k}={v}" for k, v in rec.items()))
    header = save(final=True) or header
    keep_if_best(rec)
    dctx.close()
    shipped.eval()
    return TrainResult(net=shipped, steps=step, seconds=elapsed(), history=history, header=header)


def _jsonable(o: object) -> JSONValue:
    if isinstance(o, dict):
        return {str(k): _jsonable(v) for k, v in o.items()}
    if isinstance(o, list | tuple):
        return [_jsonable(v) for v in o]
    if isinstance(o, float):
        return o if math.isfinite(o) else None
    if isinstance(o, np.generic):
        return _jsonable(o.item())
    if o is None or isinstance(o, str | int | bool):
        return o
    return str(o)
