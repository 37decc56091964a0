"""analysis/identity.py, the one home of what identifies a run's result: the read side's identity columns, the
runner's resume fingerprint and a campaign's job keys derive from it."""

from cone_mj.analysis.identity import RESULT_COLUMNS, RESULT_KEYS, job_key, result_columns
from cone_mj.analysis.results import ID_COLUMNS
from cone_mj.experiment.cli import compose
from cone_mj.resolve.config_schema import to_plain


def test_the_identity_columns_and_the_fingerprint_derive_from_the_result_keys():
    from cone_mj.experiment.plan import plan

    config = to_plain(compose(["protocol=smoke", "method=cne", "seed=3"]))
    assert tuple(result_columns(config)) == RESULT_COLUMNS
    assert ID_COLUMNS == ("run", "sweep", *RESULT_COLUMNS, "complete", "path")
    assert tuple(plan(config).fingerprint) == RESULT_KEYS


def test_a_job_is_told_apart_by_its_method_parameters():
    """E1's CONE (credit=participations) and E4's CONE (more parameters) are other jobs than the default
    CONE."""
    base = {
        "method": {"name": "cone", "params": {}},
        "seed": 0,
        "task": {"name": "pursuit", "team_type": 2},
        "protocol": {"name": "lab", "generations": 50},
    }
    credit = {**base, "method": {"name": "cone", "params": {"credit": "participations"}}}
    e4 = {**base, "method": {"name": "cone", "params": {"credit": "participations", "gdm": "centroid"}}}
    assert len({job_key(base), job_key(credit), job_key(e4)}) == 3
    assert job_key(base) == job_key({**base, "method": {"name": "cone"}})  # configs without params
