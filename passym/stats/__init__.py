"""Statistics for gait studies (statsmodels), laid out like MATLAB's anovan and multcompare.

* :func:`anova` — N-way ANOVA over categorical factors (→ :class:`Anova`, rows :class:`AnovaRow`);
* :func:`tukey_kramer` — post-hoc pairwise comparisons on the fitted model (→ :class:`Posthoc`,
  with :class:`Comparison` and :class:`MarginalMean` records);
* :func:`anova_with_posthoc` — both at once, as ``passym stats anova`` reports them
  (→ :class:`AnovaWithPosthoc`).
"""

import lazy_loader

__getattr__, __dir__, __all__ = lazy_loader.attach_stub(__name__, __file__)
