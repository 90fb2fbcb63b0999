"""Scenario kind ``waves`` for ``marine run``: synthesise a sea state and check it.

A ``kind = "waves"`` scenario has ``[run]`` (duration, dt = sample step, seed, decimate),
``[wave]`` (see :class:`marine.config.WaveSection`) and optionally ``[probe]`` (the point where
the elevation is recorded, possibly moving at constant speed). Outputs in ``out``:

* ``waves.parquet`` and ``waves.csv``: ``t`` [s], ``elevation`` [m], ``slope_x``, ``slope_y`` [rad]
  (north / east components of the surface gradient, eq 2.5);
* ``spectrum.png``: the target spectrum against the Welch periodogram of the record;
* ``timeseries.png``: elevation and slope;
* ``autocorrelation.png``: the record's autocorrelation (time average) against the components'
  and the spectrum's (eq 2.6), at most 600 lags up to min(120 s, duration / 4, 15 Tp);
* ``summary.md``: Hs from the record (4 std) vs the spectrum, zero-crossing period, etc.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any, Literal

import numpy as np
from pydantic import Field, model_validator

from marine import waves
from marine.config import MAX_WAVE_WORK, ConfigModel, RunSection, WaveSection, validate
from marine.errors import ConfigError, NumericalError
from marine.metrics import declare
from marine.results import RunResult

__all__ = ["METRICS", "ProbeSection", "WavesScenario", "check", "run", "validate_scenario"]

#: What ``marine run`` reports of a synthesised sea state (the kind has no sweeps).
METRICS = declare(
    ("hs_record", "m", "Hs = 4 std of the recorded elevation"),
    ("hs_spectrum", "m", "Hm0 = 4 sqrt(m0) of the target spectrum"),
    ("hs_components", "m", "Hs of the synthesised components, 4 sqrt(sum a_i^2 / 2)"),
    ("tz_spectrum", "s", "zero-crossing period of the spectrum, 2 pi sqrt(m0 / m2)"),
    ("tp_spectrum", "s", "peak period of the spectrum"),
    ("t1_spectrum", "s", "mean period of the spectrum, 2 pi m0 / m1"),
    ("wmo_code", "1", "WMO sea-state code of hs_spectrum (Table 2.2)"),
    ("n_components", "1", "number of synthesised components"),
    ("tz_record", "s", "mean zero up-crossing period of the record (absent without an up-crossing)", True),
)


class ProbeSection(ConfigModel):
    """``[probe]``: recording point (NED, m) and its constant velocity."""

    x: float = Field(0.0, description="north position at t = 0, m")
    y: float = Field(0.0, description="east position at t = 0, m")
    speed: float = Field(0.0, ge=0, description="speed over ground, m/s")
    heading_deg: float = Field(0.0, ge=-360, le=360, description="course, deg from north")


class WavesScenario(ConfigModel):
    """A ``kind = "waves"`` scenario file."""

    kind: Literal["waves"]
    title: str = "wave synthesis"
    run: RunSection
    wave: WaveSection
    probe: ProbeSection = ProbeSection()

    @model_validator(mode="after")
    def _work(self) -> WavesScenario:
        n_dir = 1 if self.wave.spreading is None else self.wave.spreading.n_directions
        samples = self.run.duration / self.run.dt + 1
        work = samples * self.wave.n_components * n_dir
        if work > MAX_WAVE_WORK:
            raise ValueError(
                f"samples * wave components <= {MAX_WAVE_WORK:.0e} (run.duration / run.dt + 1 = {samples:.3g} samples, "
                f"wave.n_components * n_directions = {self.wave.n_components * n_dir})"
            )
        return self


#: Least Hs of the synthesised components, as a fraction of the spectrum's Hm0 (the band must hold
#: the sea state: 0.5 Hs = a quarter of the variance).
MIN_BAND_FRACTION = 0.5


def _zero_upcrossing_period(e: np.ndarray, dt: float) -> float | None:
    """Mean zero up-crossing period of the record, s; None when the record has no up-crossing."""
    x = e - e.mean()
    n_up = int(np.count_nonzero((x[:-1] < 0) & (x[1:] >= 0)))
    return (len(x) - 1) * dt / n_up if n_up else None


def _sample_autocorrelation(e: np.ndarray, n_lags: int) -> np.ndarray:
    """Time average ``mean(e[i] e[i + k])`` over the ``len(e) - k`` pairs, ``k < n_lags`` (by FFT)."""
    m = len(e)
    f = np.fft.rfft(e, 2 * m)
    r: np.ndarray = np.fft.irfft(f * np.conj(f), 2 * m)[:n_lags] / (m - np.arange(n_lags))
    return r


def _prepare(
    sc: WavesScenario, seed: int | None, source: str
) -> tuple[WavesScenario, int, waves.Spectrum, waves.WaveField]:
    sd = sc.run.seed if seed is None else seed
    spec = waves.spectrum_from_config(sc.wave)
    if spec is None:
        raise ConfigError(
            f"invalid scenario {source}:\nwave.spectrum: expected a spectrum for kind 'waves', got 'none'"
        )
    hm0 = spec.hm0()
    if not (math.isfinite(hm0) and hm0 > 0.0):
        raise ConfigError(
            f"invalid scenario {source}:\nwave.hs: expected a sea state with energy, got hs = {sc.wave.hs:g} "
            f"(Hm0 of the spectrum = {hm0:g} m)"
        )
    field = waves.wave_field_from_config(sc.wave, sd)
    assert field is not None
    hs_band = 4.0 * math.sqrt(max(field.variance(), 0.0))
    if not hs_band >= MIN_BAND_FRACTION * hm0:
        w = sc.wave
        raise ConfigError(
            f"invalid scenario {source}:\nwave.omega_min/omega_max: expected the band [{w.omega_min:g}, "
            f"{w.omega_max:g}] rad/s to hold the sea state (Hs of its components >= {MIN_BAND_FRACTION:g} Hm0), "
            f"got {hs_band:.3g} m of Hm0 = {hm0:.3g} m: move the band to the spectrum's peak "
            f"(Tp = {spec.peak_period():.3g} s, omega_p = {2 * math.pi / spec.peak_period():.3g} rad/s)"
        )
    if sc.wave.repetition == "error":
        field.check_duration(sc.run.duration)
    return sc, sd, spec, field


def validate_scenario(data: dict[str, Any]) -> WavesScenario:
    """Validates a ``waves`` scenario dict; errors name the key path."""
    return validate(WavesScenario, data)


def check(sc: WavesScenario, seed: int | None, source: str) -> None:
    """``marine validate``: build the spectrum and the wave field of a validated scenario, without
    synthesising."""
    _prepare(sc, seed, source)


def run(sc: WavesScenario, out: Path, seed: int | None, source: str) -> RunResult:
    """Synthesise the sea state of a validated scenario, write tables, plots and a summary into ``out``."""
    import pyarrow as pa
    import pyarrow.csv as pacsv
    import pyarrow.parquet as pq
    from matplotlib.figure import Figure
    from scipy import signal

    sc, seed, spec, field = _prepare(sc, seed, source)
    dt, duration = sc.run.dt, sc.run.duration
    n = int(math.floor(duration / dt + 1e-9)) + 1
    course = math.radians(sc.probe.heading_deg)
    vx, vy = sc.probe.speed * math.cos(course), sc.probe.speed * math.sin(course)
    rec = field.time_series(dt, n, x0=sc.probe.x, y0=sc.probe.y, vx=vx, vy=vy, with_slope=True)
    e, sx, sy = rec.elevation, rec.slope_x, rec.slope_y
    assert sx is not None and sy is not None
    for name, a in (("elevation", e), ("slope_x", sx), ("slope_y", sy)):
        bad = np.flatnonzero(~np.isfinite(a))
        if bad.size:
            raise NumericalError(
                f"waves: non-finite {name} at t = {bad[0] * dt:g} s ({a[bad[0]]}): the probe position or speed, or "
                "the frequency band, is outside what the synthesis can represent in float64"
            )
    t = dt * np.arange(n)
    keep = slice(None, None, sc.run.decimate)

    out.mkdir(parents=True, exist_ok=True)
    table = pa.table({"t": t[keep], "elevation": e[keep], "slope_x": sx[keep], "slope_y": sy[keep]})
    table = table.replace_schema_metadata(
        {"seed": str(seed), "source": source, "spectrum": spec.kind, "units": "t s, elevation m, slope rad"}
    )
    files = [out / "waves.parquet", out / "waves.csv"]
    pq.write_table(table, files[0])
    pacsv.write_csv(table, files[1])

    # spectrum vs periodogram (one-sided, rad/s: S(w) = S(f)/(2 pi))
    nper = min(len(e), max(256, int(2 ** round(math.log2(max(256.0, 400.0 / dt))))))
    f_hz, p_f = signal.welch(e, fs=1.0 / dt, nperseg=nper)
    w_p = 2 * np.pi * f_hz
    s_p = p_f / (2 * np.pi)
    wg = np.linspace(sc.wave.omega_min, sc.wave.omega_max, 500)
    fig = Figure(figsize=(7, 4))
    ax = fig.add_subplot()
    ax.plot(wg, spec.density(wg), "k-", label=f"target {spec.kind} spectrum")
    sel = (w_p > 0) & (w_p <= 1.2 * sc.wave.omega_max)
    ax.plot(w_p[sel], s_p[sel], "C1-", alpha=0.8, label="Welch periodogram of the record")
    ax.set_xlabel("omega [rad/s]")
    ax.set_ylabel("S [m^2 s]")
    if sc.probe.speed > 0:
        ax.set_title("moving probe: the record's periodogram is an encounter spectrum")
        chi = waves.propagation_direction(sc.wave.direction_deg) - course
        if sc.wave.spreading is None and waves.singular_frequency(sc.probe.speed, chi) is None:
            # single-valued map (beam to head seas): the target encounter spectrum (eq 2.22)
            enc = waves.encounter_spectrum(spec, wg, sc.probe.speed, chi)
            ax.plot(np.abs(enc.omega_e), enc.density, "C2--", label="target encounter spectrum (eq 2.22)")
    ax.legend()
    ax.grid(alpha=0.3)
    files.append(out / "spectrum.png")
    fig.savefig(files[-1], dpi=110, bbox_inches="tight")

    fig = Figure(figsize=(8, 5))
    a1, a2 = fig.subplots(2, 1, sharex=True)
    m = min(n, int(600 / dt) + 1)
    a1.plot(t[:m], e[:m], lw=0.8)
    a1.set_ylabel("elevation [m]")
    a2.plot(t[:m], np.degrees(sx[:m]), lw=0.8, label="d zeta/dx")
    a2.plot(t[:m], np.degrees(sy[:m]), lw=0.8, label="d zeta/dy")
    a2.set_ylabel("slope [deg]")
    a2.set_xlabel("t [s]")
    a2.legend()
    files.append(out / "timeseries.png")
    fig.savefig(files[-1], dpi=110, bbox_inches="tight")

    # autocorrelation (eq 2.6): the record's time average beside the components' and the spectrum's;
    # lags within 15 peak periods (the spectrum's quadrature then costs the same for every Tp), at
    # most 600 of them, the record's average over its first 2^21 samples at most
    k_max = min(int(math.floor(min(120.0, duration / 4.0, 15.0 * spec.peak_period()) / dt + 1e-9)), n - 1)
    k = np.unique(np.round(np.linspace(0, k_max, min(k_max + 1, 600))).astype(np.int64))
    lags = np.asarray(dt * k, dtype=np.float64)
    m_rec = min(n, 2**21)
    r_rec = _sample_autocorrelation(e[:m_rec], k_max + 1)[k]
    fig = Figure(figsize=(7, 4))
    ax = fig.add_subplot()
    ax.plot(lags, r_rec, "C1-", label="record (time average)" + ("" if m_rec == n else f", first {m_rec} samples"))
    r_gap = None
    if sc.probe.speed == 0:
        r_field = field.autocorrelation(lags)
        r_gap = float(np.max(np.abs(r_rec - r_field)))
        ax.plot(lags, r_field, "C0--", label=f"the {len(field)} components")
        ax.plot(lags, spec.autocorrelation(lags), "k:", label=f"{spec.kind} spectrum (eq 2.6)")
    else:
        ax.set_title("moving probe: the record's is the autocorrelation at encounter")
    ax.set_xlabel("lag [s]")
    ax.set_ylabel("R [m^2]")
    ax.legend()
    ax.grid(alpha=0.3)
    files.append(out / "autocorrelation.png")
    fig.savefig(files[-1], dpi=110, bbox_inches="tight")

    hs_rec = 4.0 * float(np.std(e))
    hs_spec = spec.hm0()
    tz_rec = _zero_upcrossing_period(e, dt)
    summary = {
        "hs_record": hs_rec,
        "hs_spectrum": hs_spec,
        "hs_components": 4.0 * math.sqrt(field.variance()),
        "tz_spectrum": spec.zero_crossing_period(),
        "tp_spectrum": spec.peak_period(),
        "t1_spectrum": spec.mean_period(),
        "wmo_code": float(waves.sea_state_code(hs_spec).code),
        "n_components": float(len(field)),
    }
    if tz_rec is not None:  # a record shorter than one wave period has no Tz: left out, not NaN
        summary["tz_record"] = tz_rec
    bad_keys = [k for k, v in summary.items() if not math.isfinite(v)]
    if bad_keys:
        raise NumericalError(f"waves: non-finite summary {', '.join(f'{k} = {summary[k]}' for k in bad_keys)}")
    rep = field.repetition_period()
    code = waves.sea_state_code(hs_spec)
    lines = [
        f"# {sc.title}",
        "",
        f"Scenario `{source}`, seed {seed}, {spec!r}, {len(field)} components "
        f"({sc.wave.discretisation}) on [{sc.wave.omega_min}, {sc.wave.omega_max}] rad/s, "
        f"{n} samples at dt = {dt} s.",
        "",
        "| quantity | record | spectrum |",
        "|---|---|---|",
        f"| Hs = 4 sqrt(m0) [m] | {hs_rec:.4f} | {hs_spec:.4f} (components: {summary['hs_components']:.4f}) |",
        f"| Tz [s] | {'-' if tz_rec is None else f'{tz_rec:.4f}'} | {summary['tz_spectrum']:.4f} |",
        f"| Tp [s] | - | {summary['tp_spectrum']:.4f} |",
        f"| T1 = 2 pi m0/m1 [s] | - | {summary['t1_spectrum']:.4f} |",
        "",
        f"WMO sea state (Table 2.2): code {code.code}, {code.description}.",
        f"Repetition period: {'none (non-uniform grid)' if rep is None else f'{rep:.1f} s'}.",
        ""
        if r_gap is None
        else f"\nAutocorrelation (eq 2.6, `autocorrelation.png`): the record's time average is within "
        f"{r_gap:.3g} m^2 ({r_gap / field.variance():.2%} of the components' variance) of the components' "
        f"at lags up to {lags[-1]:g} s.\n",
        "The record's Hs differs from the spectrum's by the sampling variability of a finite record "
        "and by the energy outside the synthesis band; Tz of the record counts zero up-crossings.",
        "",
    ]
    files.append(out / "summary.md")
    files[-1].write_text("\n".join(lines), encoding="utf-8")
    return RunResult(out=out, files=files, summary=summary)
