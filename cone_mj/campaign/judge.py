"""Each hypothesis of a campaign judged from its report: `python -m cone_mj.campaign.judge SPEC --report DIR`.

SPEC is the campaign.yaml; an experiment with a `verdict` block ({question, focus, against, family, margin}:
family {methods: N, baselines: M}, the comparisons each question's Bonferroni threshold divides 0.05 by;
margin {value: m}, the equivalence tests' margin in the value's units; both required) is judged on the
report's runs.csv and baselines.csv (cone-mj-report's tidy runs and the baselines' rows): its runs are those
committed under `runs/<experiment>/`, `against` names another folder of runs/ (or a list of them) whose
methods are the rivals (else the experiment's own methods are). Writes DIR/verdicts.md and DIR/verdicts.csv
and prints one line per verdict; `--value` judges another column (e.g. test_fitness, the training fitness on
the held-out lifetimes) into DIR/verdicts_<value>.*, beside the capture verdicts, not over them.
"""

from __future__ import annotations

import argparse
import dataclasses
import math
import sys
from pathlib import Path

import pandas as pd

from cone_mj import rundir
from cone_mj.analysis import verdicts
from cone_mj.analysis.baselines import BASELINES, SHARED
from cone_mj.analysis.sections import table
from cone_mj.analysis.series import series_of, with_context
from cone_mj.campaign.spec_file import FAMILY_KEYS, SpecError, read_spec
from cone_mj.core import messages
from cone_mj.core.checks import one_line

PROG = "python -m cone_mj.campaign.judge"


def folder_of(path) -> str | None:
    """The experiment folder of a committed run (`.../runs/<experiment>/<run>`), None for a baseline row."""
    if not isinstance(path, str) or not path:
        return None
    parts = Path(path).parts
    return parts[-2] if len(parts) >= 2 else None


def rows_of(runs: pd.DataFrame, folder: str) -> pd.DataFrame:
    """The runs of one experiment folder and the baseline rows scored on their held-out lifetimes."""
    mine = runs[runs["path"].map(folder_of) == folder]
    base = runs[runs["method"].isin(BASELINES) & runs["path"].map(folder_of).isna()]
    if mine.empty or base.empty:
        return mine
    # what fixes held-out lifetimes
    keys = [k for k in runs.columns if k in SHARED or k.startswith("protocol.")]

    def matches(b) -> bool:
        cols = [k for k in keys if pd.notna(b[k])]
        return bool((mine[cols] == b[cols].to_numpy()).all(axis=1).any())

    return pd.concat([mine, base[base.apply(matches, axis=1)]], ignore_index=True)


def folders(against: str | list[str]) -> list[str]:
    """The experiment folders a verdict's `against` names: one, or a list of them."""
    return [against] if isinstance(against, str) else list(against)


def rivals_of(runs: pd.DataFrame, name: str, folder: str) -> pd.DataFrame:
    """The rivals from one folder, each series named with it, e.g. `cone [lab-team2]`, apart from the
    experiment's own cone; SpecError when the report holds none."""
    rivals = rows_of(runs, folder)
    if rivals.empty:
        raise SpecError(f"experiment {name!r}: against={folder!r} has no runs in the report")
    return rivals.assign(series=with_context(rivals["method"], folder))


@dataclasses.dataclass
class Judged:
    name: str  # the experiment
    block: dict  # its verdict block
    verdict: verdicts.Verdict
    hours_per_seed: float  # one seed of every compared method: the focus method's and each rival's median run
    runs: int  # the experiment's own complete runs so far
    core_hours: float  # what they took (their wall_seconds, one core each)


def needs(spec: dict, value: str, where: str = "") -> None:
    """SpecError (one line) naming the first verdict block without its family (methods, baselines) or
    margin."""
    for name, e in spec.items():
        block = e.get("verdict") or {}
        family = block.get("family") or {}
        for key in [k for k in FAMILY_KEYS if k not in family] if block else []:
            raise SpecError(
                f"{where}experiment {name!r}: its verdict has no family.{key} (verdict: {{family: "
                "{methods: N, baselines: M}}: the comparisons each question's Bonferroni threshold divides "
                "0.05 by)"
            )
        if block and value not in (block.get("margin") or {}):
            raise SpecError(
                f"{where}experiment {name!r}: its verdict has no margin for {value} (verdict: {{margin: "
                f"{{{value}: m}}}}: the equivalence tests' margin, in the value's units)"
            )


def judge_all(spec: dict, runs: pd.DataFrame, value: str) -> list[Judged]:
    """Each experiment with a verdict block judged, with the compute its runs took."""
    needs(spec, value)
    runs = runs.assign(series=series_of(runs, []))
    out = []
    for name, e in spec.items():
        block = e.get("verdict")
        if not block:
            continue
        data = rows_of(runs, name)
        rivals = None
        if block.get("against"):
            found = [rivals_of(runs, name, f) for f in folders(block["against"])]
            rivals = pd.concat(found, ignore_index=True)
        try:
            v = verdicts.judge(
                data,
                block.get("focus", "cone"),
                value,
                rivals,
                family=block["family"],
                margin=float(block["margin"][value]),
            )
        except verdicts.FamilyError as err:
            raise SpecError(f"experiment {name!r}: verdict {err}") from None
        ran = pd.concat([data, rivals]) if rivals is not None else data
        ran = ran[~ran["method"].isin(BASELINES)]
        compared = [block.get("focus", "cone"), *v.pairs["b"]]
        medians = [
            ran.loc[ran["series"] == s, "wall_seconds"].median() if "wall_seconds" in ran else math.nan
            for s in compared
        ]
        hours = math.fsum(medians) / 3600 if medians and all(m == m for m in medians) else math.nan
        own = data[~data["method"].isin(BASELINES) & data["complete"].astype(bool)]
        spent = own["wall_seconds"].fillna(0) if "wall_seconds" in own else []
        out.append(Judged(name, block, v, hours, len(own), math.fsum(spent) / 3600))
    return out


REGULATION_COLUMNS = tuple(
    "run seed generations gst_first gst_last sst_first sst_last generations_with_pairs "
    "generations_recombining recombinations test_capture_fitness".split()
)


def markdown(judged, value: str, regulation: pd.DataFrame | None = None) -> str:
    """verdicts.md: per experiment its verdict, the measured order (IQM, Shapiro-Wilk, KS), the family's
    tests, the baselines and the regulation of its CONE runs (the report's regulation.csv rows of its
    folder)."""
    lines = [
        f"# Verdicts ({value} of each run's best team; `{PROG}`)\n\n",
        verdicts.__doc__.split("\n\n")[1],
        "\n",
        STATISTICS,
    ]
    for j in judged:
        name, block, v, hours = j.name, j.block, j.verdict, j.hours_per_seed
        lines += [
            f"\n## {name}: {block.get('question', '')}\n\n**{v.sentence}**\n\n",
            f"Compute so far: {j.runs} complete runs, {j.core_hours:.1f} core-hours (their wall time, one "
            "core each).\n\n",
        ]
        if v.seeds_needed is not None and math.isfinite(v.seeds_needed) and hours == hours:
            lines += [
                f"Cost of that run: {v.seeds_needed:.0f} seeds x {hours:.2f} h (one median run of each of "
                f"the {len(v.pairs) + 1} compared methods, one core) = about {v.seeds_needed * hours:.0f} "
                "core-hours.\n\n"
            ]
        if v.order.empty:
            continue
        lines += [
            "Measured order (mean and sd over runs; IQM [95 % CI]; `shapiro_p`: Shapiro-Wilk, `ks_p`: the "
            "paper's KS, both empty below 3 runs or for a constant):\n\n",
            table(v.order),
            f"\nThe family's tests at 0.05/{v.family['comparisons'].max()} (the verdict reads the rows with "
            f"{block.get('focus', 'cone')}; `test`, `p`, `significant` decide):\n\n",
            table(v.family, SHOWN),
            "\nAgainst the baselines"
            + (f" at 0.05/{v.baselines['comparisons'].max()}" if not v.baselines.empty else "")
            + ":\n\n",
            table(v.baselines, SHOWN) if not v.baselines.empty else "(no baseline rows in the report)\n",
        ]
        own = _regulation_of(regulation, name)
        if own is not None:
            lines += [
                "\nCONE's regulation per run (the report's regulation.csv):\n\n",
                table(own, list(REGULATION_COLUMNS)),
            ]
    return "".join(lines)


def _regulation_of(regulation: pd.DataFrame | None, folder: str) -> pd.DataFrame | None:
    """The regulation rows of one experiment folder's runs (None when the report has none)."""
    if regulation is None or "path" not in regulation.columns:
        return None
    own = regulation[regulation["path"].map(folder_of) == folder]
    return own if not own.empty else None


STATISTICS = (
    "\n"
    'The tests (docs/experiments.md, "Statistics"): `test`, `p`, `significant` decide: Welch\'s t, or '
    "the paired t over\n"
    "the seeds two series share when their runs are paired by construction (`pairing`: `continued`, "
    "one run's\n"
    "metrics.csv the other's first rows; `shared starts`, the same method, seed, task and protocol); "
    "`t`, `t_p`,\n"
    "`t_significant` are the paper's Student t; Mann-Whitney U is exact without ties and a permutation "
    "test with ties\n"
    "(`u_rule`); `tost_p` tests equivalence within +-`margin` (two one-sided Welch or paired t-tests, "
    "`equivalent` at the\n"
    "same threshold); `p_improvement`: P(a > b), ties half, with its 95 % bootstrap interval; IQM: the "
    "interquartile\n"
    "mean with its 95 % stratified bootstrap interval (percentile, 10,000 resamples).\n"
)

# the columns of verdicts.md's tables of tests (the statistics themselves, welch_t and paired_t, are in the
# report)
SHOWN = (
    "a b comparisons n_a n_b mean_a mean_b threshold test n_pairs p significant welch_p cohens_d "
    "p_improvement p_improvement_low p_improvement_high margin tost_p equivalent t_p t_significant u u_p "
    "u_rule u_significant"
).split()
NEEDED = ("method", "path", "complete", "seed", "task_tag", "protocol")
# the paper's fitness, held out: the verdicts the campaign READMEs quote
DEFAULT_VALUE = "test_capture_fitness"


def _read(path: Path, needed: tuple[str, ...]) -> pd.DataFrame:
    """A report's tidy CSV; SpecError (one line) when it is empty, cut short or lacks a needed column."""
    text = path.read_text()
    if text and not text.endswith("\n"):
        raise SpecError(f"{path} is cut short (it does not end with a line break): make the report again")
    try:
        frame = pd.read_csv(path)
    except (pd.errors.EmptyDataError, pd.errors.ParserError) as e:
        raise SpecError(f"{path} is not a report's table: {one_line(e)}") from None
    missing = [c for c in needed if c not in frame.columns]
    if missing:
        raise SpecError(f"{path} is not a cone-mj-report table: it lacks {', '.join(missing)}")
    return frame


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog=PROG, description=__doc__.split("\n\n")[0])
    ap.add_argument("spec", help="the campaign.yaml")
    ap.add_argument("--report", required=True, help="a cone-mj-report output folder of the campaign's runs")
    ap.add_argument("--value", default=DEFAULT_VALUE, choices=[DEFAULT_VALUE, "test_fitness", "best_fitness"])
    args = ap.parse_args(argv)
    report = Path(args.report)
    try:
        spec = read_spec(args.spec)
        needs(spec, args.value, f"{args.spec}: ")
        if not (report / "runs.csv").is_file():
            raise SpecError(f"{report}: no runs.csv there: give a cone-mj-report output folder")
        runs = _read(report / "runs.csv", (*NEEDED, args.value))
        if (report / "baselines.csv").is_file():  # the report keeps the baselines' rows apart
            runs = pd.concat(
                [runs, _read(report / "baselines.csv", (*NEEDED, args.value))], ignore_index=True
            )
        judged = judge_all(spec, runs, args.value)
        regulation = report / "regulation.csv"  # absent when no CONE run is in yet
        regulation = _read(regulation, ("path", *REGULATION_COLUMNS)) if regulation.is_file() else None
    except (SpecError, OSError) as e:
        messages.error(one_line(e), PROG)
        return 2
    if not judged:
        messages.error(f"no experiment of {args.spec} has a verdict block", PROG)
        return 2
    table_ = pd.DataFrame(
        [
            {
                "experiment": j.name,
                "verdict": j.verdict.word,
                "sentence": j.verdict.sentence,
                "seeds_needed": j.verdict.seeds_needed,
                "hours_per_seed": j.hours_per_seed,
                "runs": j.runs,
                "core_hours": j.core_hours,
            }
            for j in judged
        ]
    )
    stem = "verdicts" if args.value == DEFAULT_VALUE else f"verdicts_{args.value}"
    try:  # whole files or none (a full disk, a kill): the previous verdicts stay
        rundir.atomic_write(report / f"{stem}.md", markdown(judged, args.value, regulation).encode())
        rundir.atomic_write(report / f"{stem}.csv", table_.to_csv(index=False).encode())
    except OSError as e:
        messages.error(f"cannot write into {report}: {one_line(e)}", PROG)
        return 2
    for j in judged:
        print(f"{j.name}: {j.verdict.sentence}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
