"""Values the thesis prints for its walkers, in one place (the report and the search cite them).

Tables are as printed (the thesis's typos included); what passym computes is compared with
them, never replaced by them.
"""

from __future__ import annotations

#: Table 3.5, step-length asymmetry (eq. 3.29, percent) between the asymmetric walker and the
#: base walker, per side, as printed (the text of §3.2.3 says 9.6 % for the right step).
PRINTED_TABLE_3_5: dict[str, float] = {"left": 2.5, "right": 9.5}
