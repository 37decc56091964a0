"""The protocol tables of docs/protocols.md and the README say what conf/protocol/*.yaml holds (issue 20: docs
that cannot drift). A changed protocol YAML fails here until both tables are updated."""

import re
from pathlib import Path

import pytest
import yaml

from cone_mj.evo.params import EvoParams
from cone_mj.resolve.config_schema import ProtocolConfig

ROOT = Path(__file__).resolve().parents[1]
PROTOCOLS = sorted(p.stem for p in (ROOT / "conf" / "protocol").glob("*.yaml"))


def protocol(name: str) -> dict:
    """A protocol YAML with the schema's and EvoParams' defaults filled in."""
    raw = yaml.safe_load((ROOT / "conf" / "protocol" / f"{name}.yaml").read_text())
    params = {
        "init_low": EvoParams.init_low,
        "shared_starts": EvoParams.shared_starts,
        **raw.get("method_params", {}),
    }
    return {"approach_rule": ProtocolConfig.approach_rule, **raw, "method_params": params}


def table_rows(text: str, header: str) -> dict[str, list[str]]:
    """protocol name -> the cells of its row, in the markdown table whose header row starts with `header`."""
    lines = text.splitlines()
    start = next(i for i, line in enumerate(lines) if line.startswith(header))
    rows = {}
    for line in lines[start + 2 :]:
        if not line.startswith("|"):
            break
        cells = [c.strip() for c in line.strip("|").split("|")]
        rows[cells[0].strip("`")] = cells[1:]
    return rows


def expected_cells(p: dict) -> list[str]:
    """docs/protocols.md's row for a protocol, rendered from its YAML."""
    scale = p["population_scale"]
    weight = p["approach_weight"]
    return [
        str(p["generations"]),
        "paper (Table 3)" if scale == 1.0 else f"paper x {scale:g}",
        f"{p['n_epochs']} x {p['iterations']:,}",
        f"{p['arena_side']:g} m",
        p["physics"],
        "on" if p["idle_exclusion"] else "off",
        f"{weight:g}, `{p['approach_rule']}`" if weight else "0",
        f"U[{p['method_params']['init_low']:g}, 1]",
        "shared per generation" if p["method_params"]["shared_starts"] else "own per evaluation",
    ]


def test_every_protocol_has_a_row_in_both_tables():
    docs = table_rows((ROOT / "docs" / "protocols.md").read_text(), "| protocol | generations |")
    readme = table_rows((ROOT / "README.md").read_text(), "| protocol | what it runs")
    assert sorted(docs) == PROTOCOLS
    assert sorted(readme) == PROTOCOLS


@pytest.mark.parametrize("name", PROTOCOLS)
def test_the_docs_table_row_is_the_yaml(name):
    docs = table_rows((ROOT / "docs" / "protocols.md").read_text(), "| protocol | generations |")
    assert docs[name] == expected_cells(protocol(name))


@pytest.mark.parametrize("name", PROTOCOLS)
def test_the_readme_row_states_the_yaml(name):
    p = protocol(name)
    row = table_rows((ROOT / "README.md").read_text(), "| protocol | what it runs")[name][0]
    epochs = f"{p['n_epochs']} epoch{'s' if p['n_epochs'] > 1 else ''} of {p['iterations']:,} iterations"
    wanted = [f"{p['generations']:,} generations", epochs, f"{p['arena_side']:g} m arena"]
    if p["physics"] == "planar":
        wanted.append("the planar robots")
    if p["approach_weight"]:
        wanted.append(f"approach term ({p['approach_weight']:g}, `{p['approach_rule']}`)")
    lo = p["method_params"]["init_low"]
    if lo != EvoParams.init_low:
        wanted.append(f"initial genes U[{lo:g}, 1]")
    missing = [w for w in wanted if w not in row]
    assert missing == [], f"README's {name} row does not say {missing}"
    assert set(re.findall(r"(\d+) generations", row.replace(",", ""))) == {str(p["generations"])}


def test_the_size_bounds_docs_protocols_states_are_the_code_s():
    """docs/protocols.md names each size key's upper bound as the checks hold it (issue 36, case 7)."""
    from cone_mj.experiment.plan import SIZE_MAX
    from cone_mj.tasks.spec import MAX_ITERATIONS
    from cone_mj.world.config import MAX_ARENA_SIDE

    text = " ".join((ROOT / "docs" / "protocols.md").read_text().split())
    for key, most in {**SIZE_MAX, "iterations": MAX_ITERATIONS}.items():
        assert f"`protocol.{key}` 1-{most:,}" in text, key
    assert f"to {MAX_ARENA_SIDE:g} m" in text
