"""The command line: every marine error, OS error, usage error and Ctrl-C ends in one line.

Each test reproduces a defect of issue 14 as it was reported (tracebacks, vanished brackets,
half-written or empty --out folders) and checks the one-line message and the exit code.
"""

from __future__ import annotations

import errno
import os
from pathlib import Path

import pytest

from marine import cli
from marine.config import MAX_RECORDED, MAX_STEPS, SEED_MAX
from marine.runners import KINDS

WAVES = """kind = "waves"
title = "tiny sea"
[run]
duration = 20.0
dt = 0.5
control_dt = 0.5
seed = 3
[wave]
spectrum = "jonswap"
hs = 2.0
tp = 8.0
n_components = 16
repetition = "ignore"
"""

DP = """kind = "dp"
[run]
duration = 10.0
dt = 0.1
control_dt = 0.5
"""

CAPABILITY = """kind = "capability"
[vessel]
name = "supply"
length = 76.2
beam = 18.8
draft = 6.0
frontal_wind_area = 180.0
lateral_wind_area = 650.0
[[thrusters]]
name = "t"
kind = "azimuth"
x = 0.0
y = 0.0
f_max = 1e5
"""


def _marine(capsys: pytest.CaptureFixture[str], *args: str) -> tuple[int, str]:
    """Run ``marine ARGS`` in-process; (exit code, stderr)."""
    with pytest.raises(SystemExit) as exc:
        cli.main(list(args))
    err = capsys.readouterr().err
    code = exc.value.code
    return (code if isinstance(code, int) else 0), err


def _one_error_line(err: str) -> str:
    lines = [ln for ln in err.splitlines() if ln.strip()]
    assert len(lines) == 1, err
    assert lines[0].startswith("error: "), err
    assert "Traceback" not in err
    return lines[0]


def _write(tmp_path: Path, text: str, name: str = "s.toml") -> Path:
    p = tmp_path / name
    p.write_text(text, encoding="utf-8")
    return p


# ----------------------------------------------------------------- defect 8: integer ranges


def test_negative_seed_is_a_usage_error(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    code, err = _marine(capsys, "run", "dp_supply_station_keeping", "--seed", "-5", "--out", str(tmp_path / "o"))
    line = _one_error_line(err)
    assert code == 2 and "--seed" in line and "-5" in line and str(SEED_MAX) in line
    assert not (tmp_path / "o").exists()


def test_seed_above_u64_is_a_usage_error(capsys: pytest.CaptureFixture[str]) -> None:
    code, err = _marine(capsys, "validate", "dp_supply_station_keeping", "--seed", str(SEED_MAX + 1))
    assert code == 2 and "--seed" in _one_error_line(err)


def test_negative_threads_is_a_usage_error(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    code, err = _marine(capsys, "capability", "capability_osv", "--threads", "-1", "--out", str(tmp_path / "o"))
    assert code == 2 and "--threads" in _one_error_line(err)


def test_workers_zero_is_a_usage_error(capsys: pytest.CaptureFixture[str]) -> None:
    code, err = _marine(capsys, "sweep", "dp_supply_sweep", "--workers", "0")
    assert code == 2 and "--workers" in _one_error_line(err)


def test_nan_step_deg_is_a_usage_error(capsys: pytest.CaptureFixture[str]) -> None:
    code, err = _marine(capsys, "capability", "capability_osv", "--time-domain", "--step-deg", "nan")
    assert code == 2 and "--step-deg" in _one_error_line(err)


@pytest.mark.parametrize(
    ("text", "field"),
    [
        (DP.replace("control_dt = 0.5", "control_dt = 0.5\ndecimate = " + str(10**30)), "run.decimate"),
        (DP.replace("control_dt = 0.5", "control_dt = 0.5\nseed = -1"), "run.seed"),
        (DP.replace("control_dt = 0.5", f"control_dt = 0.5\nseed = {2**64}"), "run.seed"),
        (DP + '[[faults]]\nthruster = 100000000000000000000000\nkind = "loss"\nt_start = 0.0\n', "faults[0].thruster"),
        (DP + "[output]\ncsv_decimate = 100000000000000000000000\n", "output.csv_decimate"),
        (CAPABILITY + "[time_domain]\nseeds = [-1]\n", "time_domain.seeds[0]"),
        (CAPABILITY + f"[time_domain]\nseeds = [{2**64}]\n", "time_domain.seeds[0]"),
        (CAPABILITY + "[analysis]\nfailure_groups = [[100000000000000000000000]]\n", "failure group"),
    ],
)
def test_out_of_range_integers_name_the_field(
    capsys: pytest.CaptureFixture[str], tmp_path: Path, text: str, field: str
) -> None:
    code, err = _marine(capsys, "validate", str(_write(tmp_path, text)))
    line = _one_error_line(err)
    assert code == 2 and field in line


# ----------------------------------------------------------------- defect 3: sizes capped before allocating


@pytest.mark.parametrize("kind", ["dp", "waves"])
def test_huge_duration_over_dt_is_refused_before_allocating(
    capsys: pytest.CaptureFixture[str], tmp_path: Path, kind: str
) -> None:
    # the reported abort: `memory allocation of 3680000000368 bytes failed` (1e11 steps)
    base = DP if kind == "dp" else WAVES
    text = base.replace("duration = 10.0", "duration = 1e10").replace("duration = 20.0", "duration = 1e10")
    code, err = _marine(capsys, "run", str(_write(tmp_path, text)), "--out", str(tmp_path / "o"))
    line = _one_error_line(err)
    assert code == 2 and "run: expected duration / dt <=" in line and str(MAX_STEPS) in line
    assert not (tmp_path / "o").exists()


def test_recorded_samples_are_capped(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    steps = MAX_STEPS  # allowed steps, but one recorded sample each is over MAX_RECORDED
    text = DP.replace("duration = 10.0", f"duration = {steps * 0.1}")
    code, err = _marine(capsys, "validate", str(_write(tmp_path, text)))
    line = _one_error_line(err)
    assert code == 2 and str(MAX_RECORDED) in line and "decimate" in line
    ok = text.replace("control_dt = 0.5", f"control_dt = 0.5\ndecimate = {2 * steps // MAX_RECORDED}")
    code, err = _marine(capsys, "validate", str(_write(tmp_path, ok)))
    assert code == 0, err


def test_wave_components_times_directions_capped(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    text = (
        WAVES.replace("n_components = 16", "n_components = 100000") + "[wave.spreading]\ns = 2.0\nn_directions = 181\n"
    )
    code, err = _marine(capsys, "validate", str(_write(tmp_path, text)))
    assert code == 2 and "wave: expected n_components * spreading.n_directions" in _one_error_line(err)


def test_capability_direction_step_capped(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    text = CAPABILITY + "[analysis]\ndirection_step_deg = 1e-300\n"
    code, err = _marine(capsys, "validate", str(_write(tmp_path, text)))
    assert code == 2 and "analysis.direction_step_deg" in _one_error_line(err)


# ----------------------------------------------------------------- defect 11: strict types, non-finite values


@pytest.mark.parametrize(
    ("text", "field"),
    [
        (WAVES.replace("duration = 20.0", 'duration = "60"'), "run.duration: expected a number, got '60'"),
        (WAVES.replace("hs = 2.0", "hs = true"), "wave.hs: expected a number, got True"),
        (WAVES.replace("seed = 3", "seed = 3.0"), "run.seed: expected an integer, got 3.0"),
        (WAVES.replace("seed = 3", "seed = true"), "run.seed: expected an integer, got True"),
        (WAVES.replace("hs = 2.0", "hs = nan"), "wave.hs: expected a finite number"),
        (WAVES.replace("tp = 8.0", "tp = inf"), "wave.tp: expected a finite number"),
        (WAVES.replace('title = "tiny sea"', "title = 5"), "title: expected a string, got 5"),
        (DP + "[output]\nplots = 1\n", "output.plots: expected true or false, got 1"),
    ],
)
def test_lax_types_and_non_finite_values_are_refused(
    capsys: pytest.CaptureFixture[str], tmp_path: Path, text: str, field: str
) -> None:
    code, err = _marine(capsys, "validate", str(_write(tmp_path, text)))
    assert code == 2 and field in _one_error_line(err)


def test_integers_are_accepted_for_numbers(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    code, err = _marine(capsys, "validate", str(_write(tmp_path, WAVES.replace("duration = 20.0", "duration = 20"))))
    assert code == 0, err


# ----------------------------------------------------------------- defect 7: encodings, binary, nesting


@pytest.mark.parametrize(
    ("data", "needle"),
    [
        (WAVES.encode("utf-16"), "UTF-16"),
        (WAVES.replace("tiny sea", "mer agitée").encode("latin-1"), "not UTF-8"),
        (bytes(range(256)) * 4, "not UTF-8"),
        (b'kind = "waves"\x00\x01\x02', "NUL"),
        (b"a = " + b"[" * 5000 + b"]" * 5000 + b"\n", "nested"),
        (b"a = " + b"[" * 40 + b"]" * 40 + b"\n", "nested"),
        (b"a = " + b"{b = " * 3000 + b"1" + b"}" * 3000 + b"\n", "nested"),
        (WAVES.encode()[: len(WAVES) // 2 + 7], "not valid TOML"),
    ],
)
def test_bad_files_are_one_config_error(
    capsys: pytest.CaptureFixture[str], tmp_path: Path, data: bytes, needle: str
) -> None:
    p = tmp_path / "bad.toml"
    p.write_bytes(data)
    code, err = _marine(capsys, "validate", str(p))
    line = _one_error_line(err)
    assert code == 2 and str(p) in line and "UTF-8 TOML" in line and needle in line


def test_utf8_bom_is_accepted(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    p = tmp_path / "bom.toml"
    p.write_bytes(b"\xef\xbb\xbf" + WAVES.encode())
    assert _marine(capsys, "validate", str(p))[0] == 0


def test_directory_as_scenario(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    code, err = _marine(capsys, "validate", str(tmp_path))
    assert code == 2 and "scenario" in _one_error_line(err)


# ----------------------------------------------------------------- defect 9: brackets survive


def test_brackets_survive_in_marine_errors(
    capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch, tmp_path: Path
) -> None:
    import marine.runners
    from marine.errors import ConfigError

    def boom(*_a: object, **_k: object) -> None:
        raise ConfigError("sweep: expected a [sweep] table (pip install 'marine[dask]') [red]x[/red]")

    monkeypatch.setattr(marine.runners, "check_scenario", boom)
    code, err = _marine(capsys, "validate", "whatever")
    line = _one_error_line(err)
    assert code == 2 and "a [sweep] table" in line and "'marine[dask]'" in line and "[red]x[/red]" in line


def test_brackets_survive_in_the_real_kind_error(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    code, err = _marine(capsys, "validate", str(_write(tmp_path, 'kind = "[x]"\n')))
    line = _one_error_line(err)
    # the list of kinds, brackets and quotes included, as the registry spells it
    assert code == 2 and str(sorted(KINDS)) in line and "'[x]'" in line


def test_brackets_survive_in_usage_errors_and_help(capsys: pytest.CaptureFixture[str]) -> None:
    code, err = _marine(capsys, "capability", "capability_osv", "--thr[eads]", "3")
    line = _one_error_line(err)
    assert code == 2 and "--thr[eads]" in line
    code, err = _marine(capsys, "capability", "capability_osv", "--threads", "[3]")
    assert code == 2 and "'--threads'" in _one_error_line(err)


def test_help_keeps_brackets(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as exc:
        cli.main(["sweep", "--help"])
    out = capsys.readouterr().out
    assert exc.value.code == 0 and "[sweep] table" in " ".join(out.split())


# ----------------------------------------------------------------- defects 10 and 15: the --out folder


def test_run_writes_out_atomically(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    out = tmp_path / "a" / "b" / "res"
    code, err = _marine(capsys, "run", str(_write(tmp_path, WAVES)), "--out", str(out))
    assert code == 0, err
    assert (out / "summary.md").is_file() and (out / "waves.parquet").is_file()
    assert sorted(p.name for p in out.parent.iterdir()) == ["res"]  # no temporary sibling left


def test_refusal_leaves_no_folder(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    out = tmp_path / "new" / "res"
    code, err = _marine(capsys, "run", str(_write(tmp_path, WAVES.replace("hs = 2.0", "hs = -1.0"))), "--out", str(out))
    assert code == 2 and "wave.hs" in _one_error_line(err)
    assert not (tmp_path / "new").exists()


def test_out_is_an_existing_file(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    out = _write(tmp_path, "x", "taken")
    code, err = _marine(capsys, "run", str(_write(tmp_path, WAVES)), "--out", str(out))
    line = _one_error_line(err)
    assert code == 2 and str(out) in line and "existing file" in line
    assert out.read_text() == "x"


def test_out_below_a_file(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    blocker = _write(tmp_path, "x", "blocker")
    code, err = _marine(capsys, "run", str(_write(tmp_path, WAVES)), "--out", str(blocker / "res"))
    line = _one_error_line(err)
    assert code == 2 and "ENOTDIR" in line
    # the folder asked for, not the temporary sibling the run would have written into
    assert repr(str(blocker / "res")) in line and ".partial" not in line, line


def test_non_empty_out_needs_force(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    out = tmp_path / "res"
    out.mkdir()
    (out / "old.txt").write_text("old")
    scenario = str(_write(tmp_path, WAVES))
    code, err = _marine(capsys, "run", scenario, "--out", str(out))
    line = _one_error_line(err)
    assert code == 2 and "--force" in line and str(out) in line
    assert (out / "old.txt").read_text() == "old"
    code, err = _marine(capsys, "run", scenario, "--out", str(out), "--force")
    assert code == 0, err
    assert (out / "summary.md").is_file() and not (out / "old.txt").exists()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["res", "s.toml"]


def test_empty_out_is_reused(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    out = tmp_path / "res"
    out.mkdir()
    assert _marine(capsys, "run", str(_write(tmp_path, WAVES)), "--out", str(out))[0] == 0
    assert (out / "summary.md").is_file()


@pytest.mark.parametrize(
    ("code_", "advice"),
    [(errno.ENOSPC, "free some disk space"), (errno.EACCES, "choose a folder you can write to")],
)
def test_disk_full_and_unwritable_mid_run(
    capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch, tmp_path: Path, code_: int, advice: str
) -> None:
    import pyarrow.csv

    def full(_table: object, path: object, *_a: object, **_k: object) -> None:
        raise OSError(code_, os.strerror(code_), str(path))

    monkeypatch.setattr(pyarrow.csv, "write_csv", full)
    out = tmp_path / "res"
    code, err = _marine(capsys, "run", str(_write(tmp_path, WAVES)), "--out", str(out))
    line = _one_error_line(err)
    assert code == 2 and "waves.csv" in line and advice in line and errno.errorcode[code_] in line
    assert sorted(p.name for p in tmp_path.iterdir()) == ["s.toml"]  # neither out nor a partial folder


@pytest.mark.skipif(os.name != "posix" or os.geteuid() == 0, reason="root can write anywhere")
def test_unwritable_parent(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    ro = tmp_path / "ro"
    ro.mkdir()
    ro.chmod(0o500)
    try:
        code, err = _marine(capsys, "run", str(_write(tmp_path, WAVES)), "--out", str(ro / "res"))
    finally:
        ro.chmod(0o700)
    assert code == 2 and str(ro) in _one_error_line(err)


def test_interrupted_run_leaves_out_untouched(
    capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch, tmp_path: Path
) -> None:
    import pyarrow.csv

    def interrupt(*_a: object, **_k: object) -> None:
        raise KeyboardInterrupt

    monkeypatch.setattr(pyarrow.csv, "write_csv", interrupt)  # after waves.parquet was written
    out = tmp_path / "res"
    out.mkdir()
    code, err = _marine(capsys, "run", str(_write(tmp_path, WAVES)), "--out", str(out))
    assert code == 130 and err.strip() == "interrupted"
    assert list(out.iterdir()) == [] and sorted(p.name for p in tmp_path.iterdir()) == ["res", "s.toml"]


def test_debug_shows_the_exception(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    from marine.errors import ConfigError

    with pytest.raises(ConfigError):
        cli.main(["--debug", "validate", str(_write(tmp_path, WAVES.replace("hs = 2.0", "hs = -1.0")))])
    cli._DEBUG[0] = False


def test_validate_accepts_every_bundled_scenario(capsys: pytest.CaptureFixture[str]) -> None:
    from marine.runners import bundled_scenarios

    for name in bundled_scenarios():
        code, err = _marine(capsys, "validate", name)
        assert code == 0, (name, err)


# ----------------------------------------------------------------- no silent non-finite results (found by fuzzing)


@pytest.mark.parametrize(
    ("text", "field"),
    [
        (DP + "[vessel]\neta0 = [1e300, 0.0, 0.0]\n", "vessel.eta0[0]"),  # was: ise_north = inf, exit 0
        (DP + "[[setpoints]]\nt_start = 0.0\nnorth = 1e300\n", "setpoints[0].north"),
        (DP + "[[setpoints]]\nt_start = 5.0\n", "setpoints: expected t_start strictly increasing"),
        (WAVES.replace("hs = 2.0", "hs = 1e-300"), "wave.hs: expected a sea state with energy"),  # was: tz = nan
        # was: hs_record = 0, tz = nan; then refused by the band check; now by the period range
        (WAVES.replace("tp = 8.0", "tp = 1e-9"), "wave.tp: expected a wave period in [0.01, 1000] s"),
        (WAVES.replace("tp = 8.0", "tp = 1e9"), "wave.tp: expected a wave period in [0.01, 1000] s"),  # hs_record 4e-15
        (WAVES + "omega_max = 1e300\n", "wave.omega_max: expected a number <= 100"),  # was: hs_record = nan
        # the core refused these naming its own parameter (blendermann.s_l), not the scenario key
        (
            CAPABILITY.replace("lateral_wind_area = 650.0", "lateral_wind_area = 650.0\nlateral_centroid_x = 100.0"),
            "vessel: expected lateral_centroid_x within [-length, length]",
        ),
        (DP + "[vessel]\nwind_areas = [300.0, 900.0, 76.2, 7.0, 100.0]\n", "vessel: expected wind_areas"),
        # dimensions and areas that describe no vessel (a subnormal length, a 1e-300 m^2 area)
        (DP + "[vessel]\nwind_areas = [300.0, 900.0, 5e-324, 7.0, 0.0]\n", "L_oa m in [0.01, 10000]"),
        (DP + "[vessel]\nwind_areas = [1e-300, 900.0, 76.2, 7.0, 5.0]\n", "A_L m^2 in [0.0001, 1e+07]"),
        (DP + "[vessel]\nwind_areas = [300.0, 900.0, 76.2, 1e5, 5.0]\n", "s_H m in [0, 10000]"),
        (CAPABILITY.replace("length = 76.2", "length = 5e-324"), "vessel.length: expected a number >= 0.01"),
    ],
)
def test_inputs_that_gave_non_finite_results_are_refused(
    capsys: pytest.CaptureFixture[str], tmp_path: Path, text: str, field: str
) -> None:
    code, err = _marine(capsys, "run", str(_write(tmp_path, text)), "--out", str(tmp_path / "o"))
    assert code == 2 and field in _one_error_line(err)
    assert not (tmp_path / "o").exists()


def test_record_without_up_crossing_has_no_tz(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    # 3 samples of an 8 s sea: no zero up-crossing, so no record Tz (it was printed as nan)
    text = WAVES.replace("duration = 20.0", "duration = 1.0")
    out = tmp_path / "o"
    code, err = _marine(capsys, "run", str(_write(tmp_path, text)), "--out", str(out))
    assert code == 0, err
    assert "nan" not in err and "tz_record" not in err and "hs_record" in err
    assert "| Tz [s] | - |" in (out / "summary.md").read_text()


def test_sweep_error_is_one_line_with_its_brackets(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    # the progress bar is transient: it must not leave a second line before the error
    code, err = _marine(capsys, "sweep", "dp_supply_station_keeping", "--out", str(tmp_path / "sw"))
    line = _one_error_line(err)
    assert code == 2 and "expected a [sweep] table" in line
