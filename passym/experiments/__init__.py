"""Pendulum experiments: video to link angles, filtering, spectra, model vs measurement, friction.

Exported (loaded on first use):

* test footage: :func:`render` (a simulated chain filmed into a video with a known truth),
  :class:`RenderSettings`, :class:`RenderResult`;
* tracking: :func:`track` (each coloured link's angle per frame), :class:`TrackResult`,
  :class:`PivotMethod`, :class:`JointMethod`, :func:`colour_range`, :class:`ColourRange`,
  :func:`write_overlay` (check it by eye), :func:`read_csv`;
* analysis: :func:`analyse` (align, average, filter, spectral peak, model vs measurement;
  takes trials, tracking results or CSV files), :class:`Analysis`, :class:`Trial`,
  :func:`load_trial`, :func:`trial_from_track`, :func:`detect_release`, :class:`Release`,
  :class:`ReleaseMethod`, :func:`align`, :class:`Aligned`, :func:`lowpass`,
  :func:`spectrum`, :class:`Spectrum`, :class:`PeakEstimate`, :func:`model_angles`,
  :class:`ModelComparison`;
* friction: :func:`fit_friction`, :class:`FrictionFit`, :class:`FitStatus`, and the same
  bearing on matched systems :func:`same_bearing_runs` (:class:`SameBearingRun`),
  :func:`bearing_torque`.
"""

import lazy_loader

__getattr__, __dir__, __all__ = lazy_loader.attach_stub(__name__, __file__)
