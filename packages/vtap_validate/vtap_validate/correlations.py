"""The published figures the checks compare with (each with its source)."""
from __future__ import annotations

import numpy as np

BENYAHIA_ONEILL = ("Benyahia & O'Neill, Particul. Sci. Technol. 23, 169 (2005): eps = 0.390 + 1.740 / (D/d + 1.140)^2 "
                   "for randomly packed spheres, D/d >= 1.5")
RCP_LOW, RCP_HIGH = 0.63, 0.65     # random close packing of equal spheres (Scott & Kilgour 1969: 0.637; ~0.64)
RCP_SOURCE = "random close packing of equal spheres 0.63-0.65 (Scott & Kilgour 1969; Torquato et al. 2000)"
USP_1174 = "USP <1174> powder flow, table 2: excellent = Carr index <= 10 %, Hausner ratio 1.00-1.11"
EXCELLENT_HAUSNER_MAX = 1.11
EXCELLENT_CARR_MAX_PERCENT = 10.0
KNIGHT_1995 = "Knight et al., Phys. Rev. E 51, 3957 (1995): inverse-logarithmic compaction"
PHILIPPE_BIDEAU_2002 = "Philippe & Bideau, Europhys. Lett. 60, 677 (2002): stretched-exponential compaction"
PAPER_TABLE_3_1 = "Ferrez et al., Table 3-1"


def benyahia_oneill_porosity(d_ratio) -> np.ndarray:
    """Mean bed porosity of randomly packed equal spheres in a cylinder of D/d = d_ratio (whole cross-section)."""
    x = np.asarray(d_ratio, dtype=np.float64)
    return 0.390 + 1.740 / (x + 1.140) ** 2


def benyahia_oneill_packing(d_ratio) -> np.ndarray:
    """Packing fraction 1 - eps of the same correlation."""
    return 1.0 - benyahia_oneill_porosity(d_ratio)
