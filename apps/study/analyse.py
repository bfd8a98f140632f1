"""``medgest study analyse DIR``: the paper's paired tests on the answers.

Per participant and question, the mean rating of each condition over the sentences;
then across participants: a paired t-test of mimic against sgen (one-tailed, mimic >
sgen, for human-likeness; two-tailed for appropriateness, as the paper), the mean
difference with its 95 % confidence interval (two-sided, t), each condition's mean with
its 95 % CI, Cohen's d_z, and a Wilcoxon signed-rank test with the same alternative as
the non-parametric check. A participant who fails more attention checks than allowed
(a check is failed when its rating is not the one it asked for) is left out, and so is
one who did not rate both conditions of a question. Writes DIR/analysis/report.md,
results.json and boxplots.png.
"""

from __future__ import annotations

import json
import logging
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from apps.study.answers import read_rows
from apps.study.design import CONDITIONS, QUESTIONS

log = logging.getLogger(__name__)
ALTERNATIVE = {"humanlike": "greater", "appropriate": "two-sided"}  #: the paper's hypotheses
TITLES = {"humanlike": "Human-likeness (silent clips)", "appropriate": "Appropriateness (clips with speech)"}


class AnalysisError(ValueError):
    """The study cannot be analysed at all (one line)."""


@dataclass
class Data:
    #: participant -> question -> condition -> ratings
    ratings: dict[str, dict[str, dict[str, list[int]]]] = field(default_factory=dict)
    checks: dict[str, list[tuple[str, int, int]]] = field(default_factory=dict)  #: (clip, asked, given)
    problems: list[str] = field(default_factory=list)


def load(root: Path) -> Data:
    try:
        manifest = json.loads((root / "private" / "manifest.json").read_text())
    except (OSError, json.JSONDecodeError) as exc:
        raise AnalysisError(f"cannot read {root}/private/manifest.json: {exc}") from None
    rows, problems = read_rows(root / "answers.csv")
    if not rows and not problems and not (root / "answers.csv").is_file():
        raise AnalysisError(f"{root}/answers.csv does not exist: nobody has rated yet")
    clips = manifest["clips"]
    data = Data(problems=list(problems))
    for r in rows:
        c = clips.get(r["clip"])
        if c is None:
            data.problems.append(f"answer of {r['participant']} for unknown clip {r['clip']!r} ignored")
            continue
        q = r["question"]
        if q not in QUESTIONS or QUESTIONS[q]["version"] != c["version"]:
            data.problems.append(f"answer of {r['participant']} for clip {r['clip']}: question {q!r} does not fit it")
            continue
        rating = int(r["rating"])
        if c["condition"] == "check":
            data.checks.setdefault(r["participant"], []).append((r["clip"], int(c["expect"]), rating))
        else:
            per = data.ratings.setdefault(r["participant"], {}).setdefault(q, {})
            per.setdefault(c["condition"], []).append(rating)
    for msg in data.problems:
        log.warning("%s", msg)
    return data


def excluded(data: Data, max_failed: int) -> dict[str, str]:
    """Participants left out, with why."""
    out = {}
    for pid in sorted(set(data.ratings) | set(data.checks)):
        failed = [c for c in data.checks.get(pid, []) if c[1] != c[2]]
        if len(failed) > max_failed:
            out[pid] = f"failed {len(failed)} of {len(data.checks[pid])} attention checks"
    return out


def _ci(x: np.ndarray, level: float = 0.95) -> tuple[float, float]:
    from scipy import stats

    if len(x) < 2:
        return (math.nan, math.nan)
    half = stats.t.ppf(0.5 + level / 2, len(x) - 1) * np.std(x, ddof=1) / math.sqrt(len(x))
    return float(np.mean(x) - half), float(np.mean(x) + half)


def paired(mimic: np.ndarray, sgen: np.ndarray, alternative: str) -> dict[str, Any]:
    """The paired comparison of two conditions over the same participants."""
    from scipy import stats

    d = mimic - sgen
    n = len(d)
    out: dict[str, Any] = {
        "n": n,
        "alternative": alternative,
        "mimic_mean": float(np.mean(mimic)),
        "sgen_mean": float(np.mean(sgen)),
        "mimic_ci95": _ci(mimic),
        "sgen_ci95": _ci(sgen),
        "diff_mean": float(np.mean(d)),
        "diff_ci95": _ci(d),
    }
    sd = float(np.std(d, ddof=1)) if n > 1 else math.nan
    out["cohen_dz"] = float(np.mean(d) / sd) if sd and sd > 0 else math.nan
    if n >= 2 and sd > 0:
        t = stats.ttest_rel(mimic, sgen, alternative=alternative)
        out.update(t=float(t.statistic), df=n - 1, p=float(t.pvalue))
    else:
        out.update(t=math.nan, df=n - 1, p=math.nan)
    if n >= 2 and np.any(d != 0):
        w = stats.wilcoxon(mimic, sgen, alternative=alternative)
        out.update(wilcoxon_w=float(w.statistic), wilcoxon_p=float(w.pvalue))
    else:
        out.update(wilcoxon_w=math.nan, wilcoxon_p=math.nan)
    return out


def analyse(data: Data, max_failed: int = 0) -> dict[str, Any]:
    out_p = excluded(data, max_failed)
    results: dict[str, Any] = {"excluded": out_p, "problems": data.problems, "questions": {}}
    kept = [p for p in sorted(data.ratings) if p not in out_p]
    for q in QUESTIONS:
        pids, m, s, incomplete = [], [], [], []
        for pid in kept:
            per = data.ratings[pid].get(q, {})
            if all(per.get(c) for c in CONDITIONS):
                pids.append(pid)
                m.append(float(np.mean(per["mimic"])))
                s.append(float(np.mean(per["sgen"])))
            else:
                incomplete.append(pid)
        res: dict[str, Any] = paired(np.array(m), np.array(s), ALTERNATIVE[q]) if pids else {"n": 0}
        res["participants"] = pids
        res["incomplete"] = incomplete
        res["per_participant"] = {"mimic": m, "sgen": s}
        results["questions"][q] = res
    results["participants"] = {"rated": len(data.ratings), "excluded": len(out_p), "kept": len(kept)}
    return results


def _f(x: Any, nd: int = 2) -> str:
    return "n/a" if x is None or (isinstance(x, float) and math.isnan(x)) else f"{x:.{nd}f}"


def _p(x: Any) -> str:
    return "n/a" if x is None or (isinstance(x, float) and math.isnan(x)) else ("< 0.001" if x < 0.001 else f"{x:.3f}")


def report(results: dict[str, Any], max_failed: int) -> str:
    pc = results["participants"]
    lines = [
        "# Study results",
        "",
        f"{pc['rated']} participants rated; {pc['excluded']} left out for failing more than {max_failed} "
        f"attention check(s); {pc['kept']} kept.",
        "",
        "| question | n | mimic mean (95 % CI) | sgen mean (95 % CI) | difference (95 % CI) | d_z "
        "| paired t-test | Wilcoxon signed-rank |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for q, r in results["questions"].items():
        if not r.get("n"):
            lines.append(f"| {TITLES[q]} | 0 | - | - | - | - | - | - |")
            continue
        tail = "one-tailed, mimic > sgen" if r["alternative"] == "greater" else "two-tailed"
        lines.append(
            f"| {TITLES[q]} | {r['n']} | {_f(r['mimic_mean'])} ({_f(r['mimic_ci95'][0])}-{_f(r['mimic_ci95'][1])}) "
            f"| {_f(r['sgen_mean'])} ({_f(r['sgen_ci95'][0])}-{_f(r['sgen_ci95'][1])}) "
            f"| {_f(r['diff_mean'])} ({_f(r['diff_ci95'][0])}-{_f(r['diff_ci95'][1])}) | {_f(r['cohen_dz'])} "
            f"| t({r['df']}) = {_f(r['t'])}, p = {_p(r['p'])} ({tail}) "
            f"| W = {_f(r['wilcoxon_w'], 1)}, p = {_p(r['wilcoxon_p'])} |"
        )
    lines += ["", "Ratings are 0-10; each participant's mean per condition over the sentences is one pair.", ""]
    if results["excluded"]:
        lines += ["## Left out", ""] + [f"- {p}: {why}" for p, why in results["excluded"].items()] + [""]
    inc = {q: r["incomplete"] for q, r in results["questions"].items() if r.get("incomplete")}
    if inc:
        lines += ["## Incomplete (not in that question's test)", ""]
        lines += [f"- {TITLES[q]}: {', '.join(p)}" for q, p in inc.items()] + [""]
    if results["problems"]:
        lines += ["## Answers not used", ""] + [f"- {m}" for m in results["problems"]] + [""]
    lines += ["![ratings per participant](boxplots.png)", ""]
    return "\n".join(lines)


def boxplots(results: dict[str, Any], path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(9, 4.2), sharey=True)
    for ax, (q, r) in zip(axes, results["questions"].items()):
        per = r["per_participant"]
        ax.boxplot([per["mimic"], per["sgen"]], showmeans=True)
        ax.set_xticks([1, 2], ["mimic", "sgen"])
        ax.set_title(f"{TITLES[q]}\nn = {r.get('n', 0)}, p = {_p(r.get('p'))}", fontsize=10)
        ax.set_ylim(-0.5, 10.5)
        ax.grid(axis="y", alpha=0.3)
    axes[0].set_ylabel("mean rating per participant (0-10)")
    fig.tight_layout()
    fig.savefig(path, dpi=120, metadata={"Software": None})
    plt.close(fig)


def run(root: Path, max_failed: int = 0) -> tuple[dict[str, Any], Path]:
    data = load(root)
    results = analyse(data, max_failed)
    out = root / "analysis"
    out.mkdir(exist_ok=True)
    (out / "results.json").write_text(json.dumps(results, indent=2, default=float))
    boxplots(results, out / "boxplots.png")
    (out / "report.md").write_text(report(results, max_failed))
    return results, out
