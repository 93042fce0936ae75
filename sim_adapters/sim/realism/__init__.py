"""How real the simulated laser is: one estimator for real recordings and simulated scans.

:mod:`.leg_stats` measures labelled scans (clusters, legs, artefacts); :mod:`.real_set` reads
the labelled recordings of ``shared/data/leg_tracker``; :mod:`.sim_set` builds a seeded
simulated set like them; :mod:`.compare` sets each simulated figure against the real data's
spread. The tests in ``tests/sim_realism`` and ``benchmarks/sim_realism.py`` use all four.
"""
