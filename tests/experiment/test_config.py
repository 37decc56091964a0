"""Every config group option composes and validates; a bad override gives one line, exit 2, no run dir."""

import pytest

from cone_mj.control.prey import evolved_prey_path
from cone_mj.core.paths import conf_dir
from cone_mj.evo.registry import get as get_method
from cone_mj.experiment.cli import validate
from cone_mj.experiment.groups import GROUPS, group_options

from .helpers import cli, run_dirs


def population_size(name, n, scale):
    return get_method(name).Params(n_predators=n).population_for(scale)


def test_the_config_groups_on_disk_are_the_schema_options():
    for group, options in ((g, group_options(g)) for g in GROUPS):
        assert sorted(p.stem for p in (conf_dir() / group).glob("*.yaml")) == sorted(options), group


@pytest.mark.parametrize("group,option", [(g, o) for g in GROUPS for o in group_options(g)])
def test_every_group_option_composes_and_validates(group, option):
    overrides = [f"{group}={option}"]
    if group == "prey" and option == "evolved" and not evolved_prey_path().is_file():
        with pytest.raises(ValueError, match="prey='evolved' is not available"):
            validate(overrides)
        return
    cfg, plan = validate(overrides)
    assert cfg[group].name == option if group in ("task", "protocol", "prey") else True
    if group == "method":
        assert plan.method == option
        assert plan.make_method().params.population_size == plan.method_params["population_size"]
    if group == "eval":
        assert plan.pool == option


def test_defaults_are_cone_team_type_2_quick():
    cfg, plan = validate([])
    assert (plan.method, cfg.task.name, cfg.task.team_type, cfg.protocol.name) == (
        "cone",
        "pursuit",
        2,
        "quick",
    )
    assert plan.factory.spec().name == "pursuit/team_type_2"


@pytest.mark.parametrize("team_type", range(1, 11))
def test_every_team_type_validates(team_type):
    _, plan = validate([f"task.team_type={team_type}", "protocol=smoke"])
    assert plan.method_params["n_predators"] == plan.factory.spec().n_predators


@pytest.mark.parametrize("task_id", [1, 2, 3])
def test_every_validation_task_validates(task_id):
    _, plan = validate(["task=validation", f"task.task_id={task_id}", "method=mesp"])
    assert plan.factory.spec().name == f"validation/task_{task_id}"


def test_protocols_scale_populations_and_the_paper_uses_table_3():
    _, paper = validate(["protocol=paper"])
    # CONE, 3 predators: 600 // 3 in whole sub-populations
    assert paper.method_params["population_size"] == 198
    _, smoke = validate(["protocol=smoke"])
    # the smallest with a non-empty elite per sub-population
    assert smoke.method_params["population_size"] == 24
    _, explicit = validate(["protocol=smoke", "method.population_size=36"])
    assert explicit.method_params["population_size"] == 36
    # equal budgets (Sect. 3.8): CNE spends CONE's 3 x 24 + 1 elite team; MESP CONE's 2 x 300 + 12 over 2
    # populations
    assert population_size("cne", 3, 0.05) == 73 and population_size("mesp", 2, 1.0) == 306


def test_idle_exclusion_is_the_protocols_choice_and_the_override_wins():
    assert validate([])[1].factory.spec().idle_exclusion is False  # quick: the approach term, no idle penalty
    assert validate(["idle_exclusion=true"])[1].factory.spec().idle_exclusion is True
    assert validate(["protocol=lab"])[1].factory.spec().idle_exclusion is False
    assert validate(["protocol=lab", "idle_exclusion=true"])[1].factory.spec().idle_exclusion is True


def test_quick_holds_the_settings_its_docs_state():
    """make run's protocol (docs/protocols.md): planar, 0.85 m, closest_k approach term of weight 0.3."""
    spec = validate([])[1].factory.spec()
    assert spec.world.physics == "planar" and spec.world.arena_side == 0.85
    assert spec.approach_rule == "closest_k" and spec.approach_weight == 0.3 and spec.iterations == 150
    paper = validate(["protocol=paper"])[1].factory.spec()
    assert paper.approach_weight == 0.0 and paper.world.physics == "wheels" and paper.approach_rule == "kth"


def test_method_params_and_task_options_reach_the_method_and_the_world():
    _, plan = validate(["+method.params.bst=0.4", "+task.options.predator_speed=0.4", "idle_exclusion=true"])
    assert plan.make_method().params.bst == 0.4
    spec = plan.factory.spec()
    assert spec.world.predator_speed == 0.4 and spec.idle_exclusion is True


def test_protocol_method_params_reach_the_method_and_method_params_win():
    _, plan = validate(
        ["protocol=smoke", "+protocol.method_params.shared_starts=true", "+protocol.method_params.bst=0.3"]
    )
    params = plan.make_method().params
    assert params.shared_starts is True and params.bst == 0.3
    _, plan = validate(["protocol=smoke", "+protocol.method_params.bst=0.3", "+method.params.bst=0.4"])
    assert plan.make_method().params.bst == 0.4
    quick = validate([])[1].make_method().params  # quick and lab set these two
    assert quick.shared_starts is True and quick.init_low == -1.0
    _, plan = validate(["protocol.method_params.shared_starts=false", "+method.params.init_low=0.0"])
    assert plan.make_method().params.shared_starts is False and plan.make_method().params.init_low == 0.0
    paper = validate(["protocol=paper"])[1].make_method().params  # the paper's setting throughout
    assert paper.shared_starts is False and paper.init_low == 0.0


def test_the_default_prey_is_the_evolved_one_as_in_the_environment():
    cfg, plan = validate([])
    assert cfg.prey.name == "evolved" and plan.factory.prey == "evolved"


BAD = [
    (["method=foo"], "method=foo is not allowed: choose one of cne, ccga, mesp, cone, cone-1"),
    (["task=chase"], "task=chase is not allowed: choose one of pursuit, validation"),
    (["protocol=huge"], "protocol=huge is not allowed: choose one of smoke, quick, lab, search, paper"),
    (["prey=wolf"], "prey=wolf is not allowed: choose one of evolved, braitenberg"),
    (["eval=spark"], "eval=spark is not allowed: choose one of local, ray"),
    (["foo=1"], "unknown key foo: the keys are method, task"),
    (["+foo=1"], "unknown key foo"),
    (["task.foo=1"], "unknown key task.foo: the keys of task are name, team_type, task_id, options"),
    (["methd=cone"], "unknown key methd (did you mean method?)"),
    (["task.team_type=11"], "task.team_type=11 is not allowed: it must be an integer in 1-10"),
    (["task.team_type=0"], "task.team_type=0 is not allowed: it must be an integer in 1-10"),
    (["task=validation", "task.task_id=4"], "task.task_id=4 is not allowed: it must be an integer in 1-3"),
    (["task=validation", "task.team_type=2"], "task.team_type=2 is not allowed for task=validation"),
    (["method.population_size=-5"], "method.population_size=-5 is not allowed: it must be an integer >= 1"),
    (["seed=abc"], "seed=abc is not allowed: it must be an integer"),
    (["seed=-1"], "seed=-1 is not allowed: it must be an integer >= 0"),
    (["workers=-1"], "workers=-1 is not allowed"),
    (["workers=0", "workers=abc"], "workers=abc is not allowed: it must be an integer"),  # the value that won
    (
        ["protocol.generations=3", "protocol.generations=x"],
        "protocol.generations=x is not allowed: it must be an integer",
    ),
    (
        ["protocol.iterations=100000000000"],
        "protocol.iterations=100000000000 is not allowed: it must be an integer in 1-100000",
    ),
    (["protocol.n_epochs=10001"], "protocol.n_epochs=10001 is not allowed: it must be an integer in 1-10000"),
    (
        ["protocol.generations=1000001"],
        "protocol.generations=1000001 is not allowed: it must be an integer in 1-1000000",
    ),
    (["protocol.arena_side=101"], "protocol.arena_side=101.0 is not allowed: it must be at most 100 m"),
    (["idle_exclusion=maybe"], "idle_exclusion=maybe is not allowed: it must be true or false"),
    (["protocol.idle_exclusion=null"], "protocol.idle_exclusion=null is not allowed: it must not be null"),
    (["protocol.generations=0"], "protocol.generations=0 is not allowed: it must be an integer in 1-1000000"),
    (
        ["protocol.population_scale=2"],
        "protocol.population_scale=2.0 is not allowed: it must be a number in (0, 1]",
    ),
    (["+method.params.zzz=1"], "method.params.zzz is not a parameter of cone"),
    (["method.params.bst=0.4"], "add a new entry with +method.params.bst=0.4"),
    (
        ["method=mesp", "+method.params.credit=focal"],
        "method.params.credit is already set by method=mesp (to participations): override it without the +, "
        "method.params.credit=focal",
    ),
    (
        ["-m", "method=ccga,mesp", "+method.params.credit=focal"],
        "method.params.credit is already set by method=mesp (to participations)",
    ),
    (
        ["+method.params.credit=focal"],
        "method.params.credit is already set by method=cone (to participations): override it without the +",
    ),
    (["method=cone-1", "+method.params.use_gdm=true"], "cone-1 fixes use_gdm"),
    (["+task.options.speed=2"], "unknown task option 'speed'"),
    (
        ["+task.options.approach_weight=0.1"],
        "task.options.approach_weight is not allowed: set protocol.approach_weight=",
    ),
    (
        ["protocol.approach_weight=2"],
        "protocol.approach_weight=2.0 is not allowed: it must be a number in [0, 1]",
    ),
    (
        ["protocol.approach_rule=mean"],
        "protocol.approach_rule='mean' is not allowed: choose one of kth, closest_k",
    ),
    (
        ["+task.options.approach_rule=kth"],
        "task.options.approach_rule is not allowed: set protocol.approach_rule=",
    ),
    (
        ["protocol.arena_side=0.5"],
        "protocol.arena_side=0.5 is not allowed for 4 robots: it must be at least 0.66 m",
    ),
    (["+protocol.method_params.zzz=1"], "protocol.method_params.zzz is not a parameter of cone"),
    (["eval.address=auto"], "eval.address='auto' is not allowed with eval=local"),
    (
        ["eval=ray", "eval.address="],
        "eval.address='' is not allowed: it must be auto, local, HOST:PORT or ray://",
    ),
    (["eval=ray", "eval.address=http://head"], "eval.address='http://head' is not allowed"),
    (["task.team_type=1,2"], "sweep it with -m"),
    (["seed=[1"], "cannot read the overrides"),
    (["-m", "seed=0,1", "task.team_type=1,12"], "task.team_type=12 is not allowed"),
    (["resume=runs/nowhere"], "no such run directory"),
    (["resume="], "resume='' is not allowed: give the run directory to continue"),
    (
        ["seed=9223372036854775808"],
        "seed=9223372036854775808 is not allowed: it must be an integer >= 0 and < 2**63",
    ),
    (
        ["+method.params.elite_fraction=0"],
        "method.params.elite_fraction=0 is not allowed: it must be a number in (0, 1]",
    ),
    (["+method.params.elite_fraction=nan"], "method.params.elite_fraction=nan is not allowed"),
    (
        ["+method.params.elite_fraction=1e-7"],
        "method.params.elite_fraction=1e-07 is not allowed: it keeps no genotype",
    ),
    (
        ["protocol=lab", "+method.params.elite_fraction=1e-7"],
        "method.params.elite_fraction=1e-07 is not allowed: it keeps no",
    ),
    (
        ["+method.params.hidden_units=3"],
        "method.params.hidden_units=3 is not allowed: the predator network is 144",
    ),
]


@pytest.mark.parametrize("args,message", BAD, ids=[" ".join(a) for a, _ in BAD])
def test_a_bad_override_gives_one_line_exit_2_and_no_run_directory(
    tmp_path, monkeypatch, capsys, args, message
):
    monkeypatch.chdir(tmp_path)
    code, out, err = cli(capsys, *args)
    assert code == 2
    assert err.startswith("cone-mj: error: ") and err.count("\n") == 1, err
    assert message in err
    assert out == ""
    assert not (tmp_path / "runs").exists() or not any((tmp_path / "runs").rglob("*"))


def test_help_lists_every_override(capsys):
    code, out, _ = cli(capsys, "--help")
    assert code == 0
    for name in (
        "method=",
        "task=",
        "task.team_type=",
        "task.task_id=",
        "protocol=",
        "prey=",
        "eval=",
        "seed=",
        "workers=",
        "idle_exclusion=",
        "resume=",
    ):
        assert name in out, name
    for option in ("cone-1", "cone-4", "validation", "smoke", "paper", "braitenberg", "evolved", "ray"):
        assert option in out


def test_a_new_run_never_reuses_a_directory(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "old").mkdir()
    (tmp_path / "old" / "metrics.csv").write_text("generation\n0\n")
    code, _, err = cli(capsys, "protocol=smoke", "hydra.run.dir=old")
    assert code == 2 and "never reuses a directory" in err and err.count("\n") == 1
    assert (tmp_path / "old" / "metrics.csv").read_text() == "generation\n0\n"
    assert run_dirs(tmp_path) == []


def test_the_largest_seed_runs_and_resumes(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    code, _, err = cli(capsys, "protocol=smoke", "workers=0", "protocol.generations=1", f"seed={2**63 - 1}")
    assert code == 0, err
    [run] = run_dirs(tmp_path)
    code, out, err = cli(capsys, f"resume={run}")
    assert code == 0 and "already finished" in out, err


def test_compose_from_several_threads_at_once_succeeds_in_each():
    """Hydra's GlobalHydra is one per process: two campaign queues in one process (threads) composed at once
    and one failed with 'GlobalHydra is already initialized' (CI, stop 33). compose holds a lock, so each
    thread gets its config."""
    import threading

    from cone_mj.experiment.cli import compose

    barrier, errors, seeds = threading.Barrier(6), [], []

    def work(seed):
        barrier.wait()
        try:
            for _ in range(5):
                seeds.append(compose([f"seed={seed}"]).seed)
        except Exception as e:  # noqa: BLE001 - any failure in a thread is the bug
            errors.append(repr(e))

    threads = [threading.Thread(target=work, args=(s,)) for s in range(6)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert not errors, errors[:2]
    assert sorted(seeds) == sorted(s for s in range(6) for _ in range(5))
