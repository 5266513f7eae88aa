"""Regenerate tests/data/rig_sample/ (a small SYNTHETIC campaign for the tests).

    .venv/bin/python tests/data/make_rig_sample.py      # refuses to overwrite an existing sample

Toy single-DOF acceleration harmonics (gear_core.rig.virtual.toy_acceleration_harmonics, natural
frequency 9300 Hz, z1 = 20), designs original / optimum, 4 speeds, 0.1 s per speed at 51.2 kHz.
"""
from pathlib import Path

from gear_core.rig import VirtualRig, simulate_campaign, toy_acceleration_harmonics

SPEEDS_RPM = (3000.0, 12000.0, 18900.0, 27900.0)

if __name__ == "__main__":
    out = Path(__file__).with_name("rig_sample")
    harm = toy_acceleration_harmonics(SPEEDS_RPM, n_orders=6)
    s = simulate_campaign(harm, out, rig=VirtualRig(duration_s=0.1), seed=2022,
                          source="tests/data/make_rig_sample.py (toy harmonics)")
    print(s)
