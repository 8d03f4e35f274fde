"""Gain files (gains/v1 schema): exact round trips, shipped presets, atomic writes, strict load."""

from __future__ import annotations

import copy
import dataclasses
import math
import os

import jax
import numpy as np
import pytest
import yaml

from hydrajax import gains_io
from hydrajax._pytree import replace
from hydrajax.control.backstepping import BacksteppingGains
from hydrajax.control.controller import CONTROLLER_KINDS, ControllerParams, GainSchedule
from hydrajax.control.fuzzy import FuzzyParams, default_fuzzy_params
from hydrajax.control.pi import PIGains
from hydrajax.gains_io import GainsFileError

KINDS = CONTROLLER_KINDS


# --------------------------------------------------------------------------------------
# helpers
# --------------------------------------------------------------------------------------


def assert_bitwise_equal(a: ControllerParams, b: ControllerParams) -> None:
    """Same static configuration and every leaf equal to the last bit (as float64)."""
    # The treedef carries the static fields (kind, firing, options), so compare it too.
    assert jax.tree_util.tree_structure(a) == jax.tree_util.tree_structure(b)
    for x, y in zip(jax.tree_util.tree_leaves(a), jax.tree_util.tree_leaves(b), strict=True):
        xa, ya = np.asarray(x, dtype=np.float64), np.asarray(y, dtype=np.float64)
        assert xa.shape == ya.shape
        # Bytes, not ==: -0.0 == 0.0 and one-ulp differences must both count as failures.
        assert xa.tobytes() == ya.tobytes(), (xa, ya)


def file_view(params: ControllerParams) -> ControllerParams:
    """``params`` with the sections its kind's file does not hold reset to the defaults."""
    d = ControllerParams()
    if params.kind != "efabc":
        params = replace(params, fuzzy=d.fuzzy, schedule=d.schedule)
    if params.kind == "pi":
        return replace(params, backstepping=d.backstepping)
    return replace(params, pi=d.pi)


def awkward_params(kind: str, seed: int = 0) -> ControllerParams:
    """A valid controller whose every leaf has a full 53-bit mantissa (or an edge value)."""
    rng = np.random.default_rng(seed)

    def jitter(x, rel=0.3):
        return float(x) * float(np.exp(rng.uniform(-rel, rel)))

    base = ControllerParams(
        kind=kind, inflow_model="velocity", estimator_lines="fitted", include_line_volume=False
    )
    pi = PIGains(kp_ma_per_n=jitter(6e-4), ki_ma_per_n_s=jitter(5e-3))
    g = base.backstepping
    bs = BacksteppingGains(
        k1_per_s=jitter(g.k1_per_s),
        k2_per_s=jitter(g.k2_per_s),
        lambda1=5e-324,  # the smallest subnormal: repr must still round-trip
        lambda2=jitter(g.lambda2),
        tau_s=0.1 + 0.2,  # 0.30000000000000004, the classic repr test
        kappa=float(np.nextafter(1.0, 0.0)),  # one ulp below the upper bound
        gamma=jitter(g.gamma),
        theta4_init=jitter(7e8, 0.05),
        theta4_min=jitter(6e8, 0.01),
        theta4_max=jitter(18e8, 0.05),
        theta5_init=jitter(3.262e5, 0.05),
        theta5_min=jitter(2.796e5, 0.01),
        theta5_max=jitter(8.388e5, 0.05),
    )
    c = np.linspace(-6.0, 6.0, 7)
    fuzzy = FuzzyParams(
        scale_e3_per_pa=jitter(6e-6),
        scale_de3_s_per_pa=jitter(3e-7),
        # Noise below half the spacing of 2 keeps the centres ordered.
        centres_in=np.stack([c + rng.uniform(-0.5, 0.5, 7), c + rng.uniform(-0.5, 0.5, 7)]),
        widths_in=rng.uniform(0.3, 1.5, (2, 7)),
        centres_u1=np.linspace(-2.9, 2.9, 7) + rng.uniform(-0.05, 0.05, 7),
        centres_u2=np.linspace(-0.9, 0.9, 7) + rng.uniform(-0.05, 0.05, 7),
        firing="min",
    )
    sched = GainSchedule(
        delta_k1_per_s=jitter(2.0),
        delta_k2_per_s=0.0,  # Delta_k = 0 is allowed (EFABC == EABC)
        k1_min_per_s=jitter(1.0),
        k1_max_per_s=jitter(60.0),
        k2_min_per_s=jitter(100.0),
        k2_max_per_s=jitter(1500.0),
    )
    p = replace(base, w0_rad_per_s=jitter(30.0), pi=pi, backstepping=bs)
    if kind == "efabc":
        p = replace(p, fuzzy=fuzzy, schedule=sched)
    return p


METRICS = {
    "4500m": {
        "before": {"square": {"t_s_s": math.inf, "e_s_pct": 1 / 3, "finite": True}},
        "after": {"square": {"t_s_s": 0.7100000000000001, "delta_pct": -0.0}, "note": None},
    },
    "0m": {},
}
PROVENANCE = {
    "depths_m": [0.0, 4500.0, 11000.0],
    "references": ["square", "sine"],
    "loss": {"name": "nise_mean", "value": 0.012345678901234568},
    "iterations": 200,
    "seed": 0,
    "config": {"lr": 0.003, "clip": 1.0},
}


def valid_doc(kind: str = "efabc") -> dict:
    """A valid document to break one piece at a time."""
    return gains_io.gains_to_dict(ControllerParams(kind=kind), PROVENANCE, METRICS)


def write_doc(tmp_path, doc, name="gains.yaml"):
    path = tmp_path / name
    # Plain safe_dump (not our dumper) so that nan/inf/strings go in exactly as given.
    path.write_text(yaml.safe_dump(doc, sort_keys=False))
    return path


def assert_rejected(path, key: str) -> GainsFileError:
    with pytest.raises(GainsFileError) as info:
        gains_io.load_gains(path)
    err = info.value
    # The user must be told which file and which entry: both appear in the message.
    assert err.key == key, str(err)
    assert key in str(err) and str(path) in str(err)
    return err


# --------------------------------------------------------------------------------------
# round trips
# --------------------------------------------------------------------------------------


@pytest.mark.parametrize("kind", KINDS)
def test_save_load_round_trip_is_bit_exact(tmp_path, kind):
    params = awkward_params(kind)
    path = gains_io.save_gains(tmp_path / f"{kind}.yaml", params, PROVENANCE, METRICS, True)
    loaded = gains_io.load_gains(path)
    assert_bitwise_equal(loaded.params, file_view(params))
    assert loaded.partial is True
    # Recorded metrics come back exactly, +inf settling time and -0.0 included.
    assert loaded.metrics == METRICS
    assert math.copysign(1.0, loaded.metrics["4500m"]["after"]["square"]["delta_pct"]) == -1.0
    for k, v in PROVENANCE.items():
        assert loaded.provenance[k] == v
    for k in ("hydrajax_version", "jax_version", "created_utc"):
        assert isinstance(loaded.provenance[k], str) and loaded.provenance[k]


@pytest.mark.parametrize("kind", KINDS)
def test_dict_round_trip_and_leaf_types(kind):
    params = awkward_params(kind, seed=1)
    back = gains_io.params_from_dict(gains_io.gains_to_dict(params))
    loaded_leaves = jax.tree_util.tree_leaves(back)
    # Leaves must be arrays (a Python float would become a jit constant, STYLE).
    own = jax.tree_util.tree_leaves(back.pi if kind == "pi" else back.backstepping)
    assert all(isinstance(x, jax.Array) and x.dtype == np.float64 for x in own)
    assert all(np.all(np.isfinite(np.asarray(x))) for x in loaded_leaves)
    assert_bitwise_equal(back, file_view(params))
    if kind == "efabc":
        assert back.fuzzy.centres_in.shape == (2, 7) and back.fuzzy.firing == "min"


def test_file_keys_cover_every_dataclass_field():
    # A field added to a gain dataclass must be added to the schema, not silently dropped.
    names = lambda cls: {f.name for f in dataclasses.fields(cls)}  # noqa: E731
    assert set(gains_io._PI_KEYS) == names(PIGains)
    assert set(gains_io._BS_KEYS) == names(BacksteppingGains)
    assert set(gains_io._SCHEDULE_KEYS) == names(GainSchedule)
    fuzzy_fields = names(FuzzyParams) - {"centres_in", "widths_in"}
    assert fuzzy_fields <= set(gains_io._FUZZY_KEYS)
    static = {f.name for f in dataclasses.fields(ControllerParams) if f.metadata.get("static")}
    assert static - {"kind"} == set(gains_io._OPTION_KEYS)


def test_integer_gain_is_accepted_as_float(tmp_path):
    doc = valid_doc("pi")
    doc["gains"]["w0_rad_per_s"] = 30  # hand-written files often drop the ".0"
    p = gains_io.load_gains(write_doc(tmp_path, doc)).params
    assert p.w0_rad_per_s.dtype == np.float64 and float(p.w0_rad_per_s) == 30.0


def test_options_default_when_absent(tmp_path):
    doc = valid_doc("eabc")
    del doc["options"], doc["partial"]
    loaded = gains_io.load_gains(write_doc(tmp_path, doc))
    d = ControllerParams()
    assert loaded.params.inflow_model == d.inflow_model and loaded.params.adapt == d.adapt
    # Files from before `fitted` lines name no estimator lines: they ran the paper's jw.
    assert loaded.params.estimator_lines == "jw"
    assert loaded.partial is False


# --------------------------------------------------------------------------------------
# presets
# --------------------------------------------------------------------------------------


@pytest.mark.parametrize("kind", KINDS)
def test_baseline_preset_equals_dataclass_defaults(kind):
    assert_bitwise_equal(gains_io.load_preset("baseline", kind), ControllerParams(kind=kind))


@pytest.mark.parametrize("kind", KINDS)
def test_loaded_gains_do_not_retrace(kind):
    # Loaded leaves must have the avals of the dataclass defaults (weak-typed scalars,
    # float64 arrays), so swapping a file's gains into a jitted loop never recompiles.
    traces = []

    @jax.jit
    def total(p):
        traces.append(None)
        return sum(jax.numpy.sum(x) for x in jax.tree_util.tree_leaves(p))

    total(ControllerParams(kind=kind))
    total(gains_io.load_preset("baseline", kind))
    total(gains_io.load_preset("paper_literal", kind))
    assert len(traces) == 1


@pytest.mark.parametrize("name", gains_io.PRESETS)
@pytest.mark.parametrize("kind", KINDS)
def test_shipped_presets_are_up_to_date(name, kind):
    # The files are generated from code; a stale file means --write-presets was not rerun.
    assert_bitwise_equal(gains_io.load_preset(name, kind), gains_io.preset_params(name, kind))


def test_paper_literal_values():
    pi = gains_io.load_preset("paper_literal", "pi")
    assert float(pi.pi.kp_ma_per_n) == 0.002 and float(pi.pi.ki_ma_per_n_s) == 0.005
    for kind in ("eabc", "efabc"):
        p = gains_io.load_preset("paper_literal", kind)
        g = p.backstepping
        # Paper 5.4: k1 = 5e5, k2 = 1.1e5, w0 = 10; kappa = 1 is eq. (28) as printed.
        assert (float(g.k1_per_s), float(g.k2_per_s), float(p.w0_rad_per_s)) == (5e5, 1.1e5, 10)
        assert float(g.kappa) == 1.0 and float(g.lambda1) == BacksteppingGains().lambda1
    fz = gains_io.load_preset("paper_literal", "efabc").fuzzy
    assert np.array_equal(fz.widths_in, default_fuzzy_params().widths_in)


def test_list_presets_and_paths():
    assert gains_io.list_presets() == [(n, k) for n in gains_io.PRESETS for k in KINDS]
    assert gains_io.preset_path("baseline", "pi").name == "baseline_pi.yaml"
    with pytest.raises(ValueError, match="unknown preset"):
        gains_io.load_preset("tuned", "pi")
    with pytest.raises(ValueError, match="unknown controller kind"):
        gains_io.load_preset("baseline", "pid")


def test_preset_files_have_a_comment_header():
    for name, kind in gains_io.list_presets():
        text = gains_io.preset_path(name, kind).read_text()
        assert text.startswith("# ") and "--write-presets" in text


def test_write_presets_reproduces_shipped_params(tmp_path):
    written = gains_io.write_presets(tmp_path)
    assert len(written) == len(gains_io.PRESETS) * len(KINDS)
    for path in written:
        name, kind = path.stem.rsplit("_", 1)
        assert_bitwise_equal(gains_io.load_gains(path).params, gains_io.load_preset(name, kind))


# --------------------------------------------------------------------------------------
# atomic writes
# --------------------------------------------------------------------------------------


def test_crash_at_rename_leaves_original_intact(tmp_path, monkeypatch):
    path = gains_io.save_gains(tmp_path / "g.yaml", ControllerParams(kind="pi"))
    before = path.read_bytes()

    def crash(*args, **kwargs):
        raise OSError("simulated power cut")

    monkeypatch.setattr(os, "replace", crash)
    with pytest.raises(OSError, match="simulated"):
        gains_io.save_gains(path, awkward_params("efabc"))
    assert path.read_bytes() == before
    # No temp file may be left next to the target.
    assert sorted(p.name for p in tmp_path.iterdir()) == ["g.yaml"]


def test_crash_while_writing_leaves_no_file(tmp_path, monkeypatch):
    def crash(fd):
        raise OSError("disk full")

    monkeypatch.setattr(os, "fsync", crash)
    with pytest.raises(OSError, match="disk full"):
        gains_io.save_gains(tmp_path / "new.yaml", ControllerParams())
    assert list(tmp_path.iterdir()) == []


def test_save_refuses_invalid_gains_and_writes_nothing(tmp_path):
    bad = replace(ControllerParams(kind="eabc"), w0_rad_per_s=-1.0)
    with pytest.raises(GainsFileError, match=r"gains\.w0_rad_per_s"):
        gains_io.save_gains(tmp_path / "bad.yaml", bad)
    assert list(tmp_path.iterdir()) == []


def test_save_refuses_float32_gains_naming_the_key(tmp_path):
    # A file loaded with JAX in float32 and saved again would write 7-digit gains as if
    # they were the tuned float64 ones; the writer refuses and says how to enable x64.
    p = replace(ControllerParams(), w0_rad_per_s=np.float32(30.0))
    with pytest.raises(gains_io.GainsFileError, match=r"gains\.w0_rad_per_s.*float32.*x64"):
        gains_io.save_gains(tmp_path / "g.yaml", p)
    assert not (tmp_path / "g.yaml").exists()


def test_save_refuses_batched_params(tmp_path):
    from hydrajax._pytree import broadcast_batch

    batched = broadcast_batch(ControllerParams(kind="pi"), 3)
    with pytest.raises(GainsFileError, match="shape"):
        gains_io.save_gains(tmp_path / "b.yaml", batched)


def test_save_keeps_existing_file_mode(tmp_path):
    path = gains_io.save_gains(tmp_path / "g.yaml", ControllerParams(kind="pi"))
    # mkstemp's 0600 must not leak into results meant to be shared (and committed).
    assert path.stat().st_mode & 0o777 == 0o644
    path.chmod(0o640)
    gains_io.save_gains(path, ControllerParams(kind="pi"))
    assert path.stat().st_mode & 0o777 == 0o640


# --------------------------------------------------------------------------------------
# rejection: one broken piece per case; the message must name the key
# --------------------------------------------------------------------------------------


def _set(path: tuple, value):
    def mutate(doc):
        d = doc
        for k in path[:-1]:
            d = d[k]
        d[path[-1]] = value

    return mutate


def _delete(path: tuple):
    def mutate(doc):
        d = doc
        for k in path[:-1]:
            d = d[k]
        del d[path[-1]]

    return mutate


REJECTIONS = [
    # (case id, controller, mutation, key the message must name)
    ("unknown_gain", "eabc", _set(("gains", "k1_pers"), 1.0), "gains.k1_pers"),
    ("unknown_top", "pi", _set(("comment",), "hi"), "comment"),
    ("unknown_option", "pi", _set(("options", "substeps"), 4), "options.substeps"),
    ("pi_gain_in_eabc", "eabc", _set(("gains", "kp_ma_per_n"), 1e-3), "gains.kp_ma_per_n"),
    ("missing_gain", "eabc", _delete(("gains", "k2_per_s")), "gains.k2_per_s"),
    ("missing_metrics", "pi", _delete(("metrics",)), "metrics"),
    ("missing_fuzzy_key", "efabc", _delete(("fuzzy", "widths_e3")), "fuzzy.widths_e3"),
    ("missing_fuzzy", "efabc", _delete(("fuzzy",)), "fuzzy"),
    ("missing_prov", "pi", _delete(("provenance", "created_utc")), "provenance.created_utc"),
    ("string_gain", "eabc", _set(("gains", "k1_per_s"), "ten"), "gains.k1_per_s"),
    ("bool_gain", "pi", _set(("gains", "kp_ma_per_n"), True), "gains.kp_ma_per_n"),
    ("null_gain", "pi", _set(("gains", "ki_ma_per_n_s"), None), "gains.ki_ma_per_n_s"),
    ("nan_gain", "eabc", _set(("gains", "tau_s"), math.nan), "gains.tau_s"),
    ("inf_gain", "eabc", _set(("gains", "w0_rad_per_s"), math.inf), "gains.w0_rad_per_s"),
    ("negative_gain", "eabc", _set(("gains", "lambda2"), -1.0), "gains.lambda2"),
    ("zero_gain", "pi", _set(("gains", "kp_ma_per_n"), 0.0), "gains.kp_ma_per_n"),
    ("negative_ki", "pi", _set(("gains", "ki_ma_per_n_s"), -1e-9), "gains.ki_ma_per_n_s"),
    ("kappa_above_1", "eabc", _set(("gains", "kappa"), 1.5), "gains.kappa"),
    ("theta_init_low", "eabc", _set(("gains", "theta4_init"), 5e8), "gains.theta4_init"),
    ("theta_init_on_max", "eabc", _set(("gains", "theta5_init"), 8.388e5), "gains.theta5_init"),
    (
        "unordered_centres",
        "efabc",
        _set(("fuzzy", "centres_e3", 3), -5.0),
        "fuzzy.centres_e3[3]",
    ),
    ("equal_u_centres", "efabc", _set(("fuzzy", "centres_u2", 4), 0.0), "fuzzy.centres_u2[4]"),
    ("zero_width", "efabc", _set(("fuzzy", "widths_de3", 0), 0.0), "fuzzy.widths_de3[0]"),
    ("negative_width", "efabc", _set(("fuzzy", "widths_e3", 6), -0.1), "fuzzy.widths_e3[6]"),
    ("u1_outside", "efabc", _set(("fuzzy", "centres_u1", 6), 3.5), "fuzzy.centres_u1[6]"),
    ("short_list", "efabc", _set(("fuzzy", "centres_de3"), [0.0, 1.0]), "fuzzy.centres_de3"),
    ("nan_in_list", "efabc", _set(("fuzzy", "widths_e3", 2), math.nan), "fuzzy.widths_e3[2]"),
    ("zero_scale", "efabc", _set(("fuzzy", "scale_e3_per_pa"), 0.0), "fuzzy.scale_e3_per_pa"),
    ("k_min_eq_max", "efabc", _set(("fuzzy", "k1_min_per_s"), 60.0), "fuzzy.k1_min_per_s"),
    ("k_min_zero", "efabc", _set(("fuzzy", "k2_min_per_s"), 0.0), "fuzzy.k2_min_per_s"),
    ("negative_dk", "efabc", _set(("fuzzy", "delta_k1_per_s"), -2.0), "fuzzy.delta_k1_per_s"),
    ("unknown_firing", "efabc", _set(("fuzzy", "firing"), "max"), "fuzzy.firing"),
    ("unknown_controller", "pi", _set(("controller",), "pid"), "controller"),
    ("fuzzy_in_eabc", "eabc", _set(("fuzzy",), {"firing": "min"}), "fuzzy"),
    ("schema_v2", "pi", _set(("schema",), "hydrajax.gains/v2"), "schema"),
    ("unknown_inflow", "pi", _set(("options", "inflow_model"), "x"), "options.inflow_model"),
    (
        "unknown_estimator_lines",
        "pi",
        _set(("options", "estimator_lines"), "exact"),
        "options.estimator_lines",
    ),
    ("option_not_bool", "pi", _set(("options", "adapt"), "yes"), "options.adapt"),
    ("partial_not_bool", "pi", _set(("partial",), 1), "partial"),
    ("gains_not_mapping", "pi", _set(("gains",), [1.0, 2.0]), "gains"),
    ("metrics_nan", "pi", _set(("metrics", "0m"), {"M_e_n": math.nan}), "metrics.0m.M_e_n"),
    ("metrics_neg_inf", "pi", _set(("metrics", "0m"), {"mu_n": -math.inf}), "metrics.0m.mu_n"),
    ("metrics_list", "pi", _set(("metrics", "0m"), [1.0]), "metrics.0m"),
    ("prov_version_num", "pi", _set(("provenance", "jax_version"), 0.4), "provenance.jax_version"),
]


@pytest.mark.parametrize(
    ("kind", "mutate", "key"), [r[1:] for r in REJECTIONS], ids=[r[0] for r in REJECTIONS]
)
def test_invalid_content_is_rejected_naming_the_key(tmp_path, kind, mutate, key):
    doc = copy.deepcopy(valid_doc(kind))
    mutate(doc)
    assert_rejected(write_doc(tmp_path, doc), key)


def test_schema_is_checked_before_keys(tmp_path):
    # A future-version file should say "wrong schema", not list its new keys as unknown.
    doc = valid_doc("pi")
    doc["schema"], doc["new_v2_section"] = "hydrajax.gains/v2", {}
    err = assert_rejected(write_doc(tmp_path, doc), "schema")
    assert "v1" in str(err)


def test_unknown_key_suggests_the_near_miss(tmp_path):
    doc = valid_doc("eabc")
    doc["gains"]["k1_pers"] = doc["gains"].pop("k1_per_s")
    err = assert_rejected(write_doc(tmp_path, doc), "gains.k1_pers")
    assert "k1_per_s" in err.problem


def test_exponent_without_dot_gets_a_hint(tmp_path):
    # PyYAML (YAML 1.1) reads `5e5` as a string; the message should say how to fix it.
    path = write_doc(tmp_path, valid_doc("eabc"))
    path.write_text(path.read_text().replace("k1_per_s: 10.0", "k1_per_s: 5e5"))
    err = assert_rejected(path, "gains.k1_per_s")
    assert "5.0e+5" in err.problem


def test_params_from_dict_reports_without_a_file():
    doc = valid_doc("pi")
    doc["gains"]["kp_ma_per_n"] = -1.0
    with pytest.raises(GainsFileError, match=r"<dict>: gains\.kp_ma_per_n"):
        gains_io.params_from_dict(doc)


# --------------------------------------------------------------------------------------
# rejection: broken files
# --------------------------------------------------------------------------------------


def test_missing_file(tmp_path):
    path = tmp_path / "nope.yaml"
    with pytest.raises(GainsFileError, match="cannot read") as info:
        gains_io.load_gains(path)
    assert str(path) in str(info.value)


def test_empty_file(tmp_path):
    path = tmp_path / "empty.yaml"
    path.write_text("")
    assert_rejected(path, "(top level)")


@pytest.mark.parametrize("text", ["- 1\n- 2\n", "just text\n", "42\n"])
def test_non_mapping_top_level(tmp_path, text):
    path = tmp_path / "list.yaml"
    path.write_text(text)
    assert_rejected(path, "(top level)")


def test_truncated_file_half(tmp_path):
    path = gains_io.save_gains(tmp_path / "g.yaml", ControllerParams(kind="efabc"))
    text = path.read_text()
    path.write_text(text[: len(text) // 2])
    with pytest.raises(GainsFileError) as info:
        gains_io.load_gains(path)
    assert str(path) in str(info.value)


@pytest.mark.parametrize("kind", KINDS)
def test_every_truncation_is_rejected(tmp_path, kind):
    # metrics is the last, required key, so any cut-off file must fail to load (never load
    # a silently shortened gain set).  Every line end and mid-line point is tried.
    full = gains_io.dumps(gains_io.gains_to_dict(ControllerParams(kind=kind)))
    cuts = set()
    for i, ch in enumerate(full[:-1]):
        if ch == "\n":
            cuts.update({i, i + 1})
    cuts.update(range(len(full) - 12, len(full) - 1))  # inside the final `metrics: {}`
    cuts.update(range(0, len(full) - 1, 7))  # plus a stride through everything else
    for n in sorted(cuts):
        try:
            gains_io.loads(full[:n], "cut")
        except GainsFileError:
            continue
        pytest.fail(f"a file cut at {n} of {len(full)} characters loaded: {full[:n]!r}")


def test_python_object_tag_is_refused_and_not_executed(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    path = write_doc(tmp_path, valid_doc("eabc"))
    evil = "k1_per_s: !!python/object/apply:os.system ['touch PWNED']"
    path.write_text(path.read_text().replace("k1_per_s: 10.0", evil))
    err = assert_rejected(path, "gains.k1_per_s")
    assert "python/object" in err.problem
    assert not (tmp_path / "PWNED").exists()


def test_duplicate_key_is_refused(tmp_path):
    # safe_load would keep the last value silently; a gain file must be unambiguous.
    path = write_doc(tmp_path, valid_doc("pi"))
    text = path.read_text().replace("kp_ma_per_n: 0.0006", "kp_ma_per_n: 0.0006\n  kp_ma_per_n: 1")
    path.write_text(text)
    assert_rejected(path, "gains.kp_ma_per_n")


def test_alias_is_refused(tmp_path):
    path = write_doc(tmp_path, gains_io.gains_to_dict(ControllerParams(kind="pi")))
    text = path.read_text().replace("metrics: {}", "metrics:\n  a: &x {b: 1.0}\n  c: *x")
    path.write_text(text)
    assert_rejected(path, "metrics.c")


def test_unquoted_timestamp_is_refused(tmp_path):
    # An unquoted ISO time is a YAML timestamp (a datetime), not the string we require.
    path = write_doc(tmp_path, valid_doc("pi"))
    text = path.read_text()
    created = yaml.safe_load(text)["provenance"]["created_utc"]
    path.write_text(text.replace(f"'{created}'", "2024-01-02T03:04:05Z"))
    assert_rejected(path, "provenance.created_utc")


def test_invalid_utf8(tmp_path):
    path = tmp_path / "bin.yaml"
    path.write_bytes(b"\xff\xfe\x00garbage")
    with pytest.raises(GainsFileError):
        gains_io.load_gains(path)
