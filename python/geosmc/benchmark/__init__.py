"""``geosmc benchmark``: every controller on every scenario, one set of metrics, one fair
tuning rule.

The laws' default gains are matched to Table 1's GSMC (the same small-angle error dynamics;
``rust/src/controllers/matched.rs``); the Euclidean baseline keeps the paper's own Table 1
gains. The comparison then measures what the laws do differently: large angles, unwinding,
robustness to the model, noise, limits and disturbances. Nothing is tuned per scenario.

Every cell (controller × scenario) reports the same metrics (names of
:data:`geosmc.metrics.LABELS`), computed from the true state at every step:

- ``t_last_angle_above_2deg``: the settling time, the last time the sign-free attitude error
  angle ``2 acos|q0,e|`` exceeds 2° (the laws that accept ``q_e = −1̄`` are not penalised);
- ``angle_final_deg``; ``peak_tau`` (peak ‖τ‖, N m); ``energy_final`` (E(t_final));
- ``travel``: ``∫‖ω_e‖ dt`` (rad), the angle turned relative to the reference (unwinding
  shows as a larger travel);
- ``switches``: changes of the sign h from one step to the next (its value at t = 0 is the
  law's initialization, not a switch; 0 for a law without one);
- ``steady_angle_p99`` and ``angle_offset``: the 99th percentile and the mean of the angle
  over the run's last 50 s (the noise's steady state, the disturbance's offset; the noise run
  lasts 200 s so that every law has settled before that window).

The reaction-wheel scenarios (``rw_*``) fly every law on :data:`WHEELS`, a four-wheel
pyramid, and add the wheels' metrics: ``wheel_speed_peak`` (rad/s), ``time_at_torque_limit``
and ``time_at_speed_limit`` (s during which at least one wheel is at its limit) and
``wheel_energy`` (``∫Σ|uᵢΩᵢ| dt``, J, the mechanical work of the motors in either direction).

The flight scenarios (``flight_sensors``, ``gyro_bias``, ``star_tracker_outage``) fly Table 1
on the estimate of a MEKF that fuses :data:`FLIGHT_SENSORS` (a small satellite's star tracker
and a MEMS gyro with a bias) in place of the paper's noise, and add ``pointing_p99_arcsec``
(the true error angle's 99th percentile over the last 50 s, in arcseconds),
``estimation_p99_arcsec`` (the MEKF's error angle, the same way) and ``tau_variation``
(``Σ‖τ_k − τ_{k−1}‖`` over every step, N m: how much the law's torque chatters on the
estimate). The noise verdict's question, whether the GSMC's advantage under the paper's noise
survives a real estimator, is answered by a verdict line of ``flight_sensors``.

The random starts are a Monte Carlo (q(0), q_d(0) uniform on S³, ω(0) uniform in the
1 rad/s ball, no model error or noise, 200 s): the settling time's p50/p99 (a run that ends
above 2° counts as 200 s), the final angle's p99 and maximum, the share of runs ending above
2°, and the medians of the others.

Verdict lines compare lower-is-better metrics; differences below :data:`RESOLUTION` (or
0.5 %) are ties.
"""

from __future__ import annotations

from geosmc.benchmark.catalogue import *  # noqa: F403
from geosmc.benchmark.metrics import *  # noqa: F403
from geosmc.benchmark.report import *  # noqa: F403
from geosmc.benchmark.run import *  # noqa: F403
from geosmc.benchmark.verdicts import *  # noqa: F403
