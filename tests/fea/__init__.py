"""Independent finite-element cross-checks of parastiff (OpenSeesPy frame models).

Nothing here uses parastiff: the frame builder takes plain Python descriptions of posed legs
(see :mod:`fea.opensees_frame`) and returns what a real finite-element engine computes.
"""
