"""Human gait studies: C3D treadmill trials to step, time and force symmetry (thesis ch. 4).

* one trial: :func:`read_trial` (a C3D file), :func:`analyse_trial` (→ :class:`TrialAnalysis`),
  :func:`load_marker_map`;
* the study: :func:`session_plan` / :func:`write_plan` (the Table 4.1 protocol),
  :func:`run_study` (→ :class:`StudyResult`), :func:`read_manifest`;
* synthetic data with known truth: :func:`write_synthetic_trial` (→ :class:`SyntheticTruth`),
  :func:`write_synthetic_study` (→ :class:`SyntheticStudy`), :class:`Effects`,
  :class:`Population`.
"""

import lazy_loader

__getattr__, __dir__, __all__ = lazy_loader.attach_stub(__name__, __file__)
