"""Capability: a static DP capability polar of a small vessel (a bow tunnel thruster and two aft
azimuths) built from Python objects, no scenario file; 30 deg steps, intact and with each single
thruster failed.

Run: ``python examples/python/capability.py``. Rust twin: ``examples/rust/capability.rs``.
"""

from __future__ import annotations

from marine.capability import CapabilityScenario, ThrusterSection, VesselSection, run_capability


def main() -> None:
    sc = CapabilityScenario(
        vessel=VesselSection(
            name="box", length=80.0, beam=18.0, draft=6.0, frontal_wind_area=300.0, lateral_wind_area=900.0
        ),
        thrusters=[
            ThrusterSection(name="bow", kind="tunnel", x=35.0, y=0.0, f_max=2e5),
            ThrusterSection(name="az_p", kind="azimuth", x=-35.0, y=-6.0, f_max=5e5),
            ThrusterSection(name="az_s", kind="azimuth", x=-35.0, y=6.0, f_max=5e5),
        ],
        analysis={"direction_step_deg": 30.0},
    )
    res = run_capability(sc)
    print(res)
    print(res.to_pandas()[["direction_deg", "intact", "fail:bow", "worst_single"]].to_string(index=False))


if __name__ == "__main__":
    main()
