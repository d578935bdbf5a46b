"""The studies beyond the paper: demonstrators unlike the default, and action babbling without labels.

Step 5 (:func:`how_far`) repeats the mirroring with demonstrators that are slower or faster, stand
elsewhere or look unlike the default.  Step 6 (:func:`babbling_study`) lets the robot babble random
action codes into a vocabulary of its own, storing only what it saw and did (the vision code of
each babbled execution whose target it saw move, under the code's own name, never a simulator
judgement), and mirrors the default demonstrations again through that vocabulary, from each
demonstration's initial scene, at growing vocabulary sizes.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from bodyschema.behaviour.action_babbling import CodeBabbler
from bodyschema.behaviour.synergies import code_text
from bodyschema.experiments.action_mirroring.config import DemonstratorConfig, RobustnessConfig
from bodyschema.experiments.action_mirroring.grading import Grader
from bodyschema.experiments.action_mirroring.metrics import BabblingStudy, HowFar, Trial, Vocabulary
from bodyschema.experiments.action_mirroring.protocol import execute_mirrored, self_action
from bodyschema.experiments.action_mirroring.session import Session
from bodyschema.experiments.action_mirroring.stream import demonstration_stream
from bodyschema.models.mirror_memory import MirrorMemory

__all__ = ["how_far", "babbling_study", "checkpoints"]


# ---------------------------------------------------------------------------------- 5. how far
Condition = tuple[str, str, dict[str, Any]]  # (kind, name, demonstrator settings changed)


def _conditions(r: RobustnessConfig, d: DemonstratorConfig) -> list[Condition]:
    """(kind, name, demonstrator settings) of each demonstrator of the study."""
    conds: list[Condition] = [("speed", f"{v:g}", {"speed_scale": float(v)}) for v in r.speeds]
    conds += [("side", side, {"side": side}) for side in r.sides]
    for k, rgba in enumerate(r.rgbas):
        name = ["white glove (robot-like)", "red glove"][k] if k < 2 else str(rgba)
        conds.append(("appearance", name, {"rgba": list(rgba)}))
    if d.kind == "person":
        conds += [("hand", h, {"hand": h}) for h in r.hands if h != d.hand]
        if r.twin:
            conds.append(("demonstrator", "twin", {"kind": "twin", "hand": "right"}))
    return conds


def how_far(s: Session, g: Grader) -> HowFar:
    """Step 5 (beyond the paper): mirroring demonstrators that are slower/faster, elsewhere, unlike."""
    r, d = s.cfg.robustness, s.cfg.demonstrator
    out = HowFar()
    if r.trials_per_action == 0:
        return out
    rng = s.streams["robustness"]
    for kind, name, change in _conditions(r, d):
        style = d.model_copy(update=change)
        s.replace_body(style.side, style.rgba, style.kind)
        i0 = len(g.iou)
        trials = demonstration_stream(s, g, r.trials_per_action, style, rng, f"{kind} {name}").trials
        out.ious.append(float(np.mean(g.iou[i0:])) if len(g.iou) > i0 else None)
        out.kinds.append(kind)
        out.names.append(name)
        out.rates.append(float(np.mean([t.success for t in trials])))
        out.outcomes.append([t.success for t in trials])
    s.replace_body(d.side, d.rgba)
    return out


# ---------------------------------------------------------------------------------- 6. babbling
def checkpoints(actions: int, n: int) -> list[int]:
    """The vocabulary sizes evaluated: ``n`` evenly spaced counts of babbled actions, the last all."""
    return sorted({max(1, int(round(actions * (i + 1) / n))) for i in range(n)})


def babbling_study(s: Session, g: Grader, trials: list[Trial]) -> BabblingStudy:
    """Step 6: babble ``babbling.actions`` codes, then mirror ``trials`` through that vocabulary.

    The codes come from :class:`~bodyschema.behaviour.action_babbling.CodeBabbler`
    (``babbling.strategy``).  A babbled execution is stored when the robot saw its target move
    (perception, not the simulator); pairs remember how many babbled actions came before them,
    so the vocabulary of the first ``k`` actions is a prefix of the memory.  For each trial and
    each size the nearest stored code is recalled from the trial's observed vision code and
    executed from the trial's initial scene (an execution is reused when the same code is
    recalled again for that trial).
    """
    b = s.cfg.babbling
    out = BabblingStudy()
    if b.actions == 0:
        return out
    rng, motion = s.streams["action-babbling"], s.streams["action-babbling-motion"]
    mirror, after = MirrorMemory(), []
    babbler = CodeBabbler(rng, b.strategy, b.explore, max_len=3, side="L")
    with s.ctx.phase("babbling", b.actions) as ph:
        for k in range(b.actions):
            before = len(mirror)
            code, hold = babbler.next()
            self_action(s, g, "", code, rng, Vocabulary(), mirror, motion, False, hold_first=hold)
            if len(mirror) > before:  # stored only when it saw its target move
                babbler.saw(*mirror.actions[-1][1], True)  # the code, and whether it felt it held
            after += [k + 1] * (len(mirror) - before)
            out.codes.append(code_text(code))
            ph.advance()
    out.sizes = checkpoints(b.actions, b.checkpoints)
    out.stored = [int(sum(a <= k for a in after)) for k in out.sizes]
    with s.ctx.phase("babbling mirroring", len(trials)) as ph:
        for t in trials:
            out.outcomes.append(_mirror_babbled(s, g, t, mirror, after, out.sizes))
            ph.advance()
    return out


def _mirror_babbled(
    s: Session, g: Grader, t: Trial, mirror: MirrorMemory, after: list[int], sizes: list[int]
) -> list[bool]:
    """One demonstration mirrored through the first ``k`` babbled actions, for every ``k`` in ``sizes``."""
    done: dict[str, str] = {}
    results = []
    code = None if t.observation.code is None else t.observation.code.ravel()
    for k in sizes:
        n = int(sum(a <= k for a in after))
        sub = MirrorMemory(codes=mirror.codes[:n], actions=mirror.actions[:n])
        rec = sub.recall(code, t.observation.margins)
        effect = "none"
        if rec is not None and code is not None:
            key = code_text(rec.code[0]) + str(rec.code[1])
            if key not in done:
                done[key] = execute_mirrored(s, g, rec.code, t.target, t.start)
            effect = done[key]
        results.append(t.demo_effect != "none" and effect == t.demo_effect)
    return results
