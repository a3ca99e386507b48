"""Controllers for swings: one contract, ``reset(trajectory)`` then ``torque(t, x)``.

``base`` (the contract), ``pd``, ``tvlqr``, ``feedforward`` (open loop), ``plans`` (which
shipped plan a support flies), ``registry`` (build one by name for a support), ``schedule``
(O(1) per-tick lookup), ``rollout`` (contact-free check on the pinned model).
"""
