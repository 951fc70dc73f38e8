"""Human gait studies: C3D treadmill trials to step, time and force symmetry (thesis ch. 4).

* one trial: :func:`read_trial` (a C3D file), :func:`analyse_trial` (→ :class:`TrialAnalysis`),
  :func:`load_marker_map`, :class:`PlateStatus`;
* the study: :func:`plan` (→ :class:`SessionPlan`), :func:`session_plan`, :func:`write_plan`
  (the Table 4.1 protocol),
  :func:`run_study` (→ :class:`StudyResult`), :func:`read_manifest`;
* synthetic data with known truth: :func:`write_synthetic_trial` (→ :class:`SyntheticTruth`),
  :func:`write_synthetic_study` (→ :class:`SyntheticStudy`), :class:`Effects`,
  :class:`Population`, and :func:`truth_vs_recovered` (what the ANOVA finds of them).
"""

import lazy_loader

__getattr__, __dir__, __all__ = lazy_loader.attach_stub(__name__, __file__)
