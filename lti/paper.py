"""Numbers printed in the paper, quoted for side-by-side comparison only.

Nothing here is computed by us.  Reports put these beside our results and show the
difference; no code path uses them as results.  Table 3's inputs live in
:mod:`lti.presets`.
"""

from __future__ import annotations

__all__ = ["ROAD_CASES", "TABLE5_BODY_ACC", "TABLE6_PITCH_ACC", "CONCLUSION_1", "TABLE4"]

#: The four road cases of Tables 5-6: (grade, speed m/s).
ROAD_CASES = {"A10": ("A", 10.0), "A20": ("A", 20.0), "C10": ("C", 10.0), "C20": ("C", 20.0)}

#: Table 5, RMS body acceleration (m/s^2), columns A10, A20, C10, C20.
TABLE5_BODY_ACC = {
    "S0": (0.1613, 0.2340, 0.6450, 0.9359),
    "S1": (0.1456, 0.1976, 0.5824, 0.7905),
    "S1(N)": (0.1471, 0.2024, 0.5892, 0.8094),
    "S2": (0.1485, 0.2040, 0.5936, 0.8161),
    "S2(N)": (0.1473, 0.2026, 0.5894, 0.8104),
    "S3": (0.1471, 0.1950, 0.5883, 0.7801),
    "S3(N)": (0.1484, 0.2093, 0.5943, 0.8371),
}

#: Table 6, RMS pitch angular acceleration (rad/s^2), columns A10, A20, C10, C20.
TABLE6_PITCH_ACC = {
    "S0": (0.1442, 0.2072, 0.5767, 0.8300),
    "S1": (0.1147, 0.1705, 0.4588, 0.6819),
    "S1(N)": (0.1178, 0.1732, 0.4718, 0.6930),
    "S2": (0.1392, 0.1817, 0.5566, 0.7268),
    "S2(N)": (0.1362, 0.1801, 0.5448, 0.7203),
    "S3": (0.1166, 0.1763, 0.4606, 0.7053),
    "S3(N)": (0.1270, 0.1822, 0.5086, 0.7288),
}

#: Conclusion (1): improvement (%) of body and pitch acceleration RMS over S0 on C20.
#: The paper writes "increased by" for S1(N) where it means reduced (NOTES point 17).
CONCLUSION_1 = {"S1(N)": (13.5, 16.5), "S2(N)": (13.4, 13.2), "S3(N)": (10.6, 12.2)}

#: Table 4: fluid inerters (b kg, c1 as printed "(Ns/m)^2", c2 N s/m).
TABLE4 = ((800.0, 2500.0, 4.653e5), (471.0, 1325.0, 2.734e5), (361.0, 1015.0, 2.094e5))
