"""The studies: the paper's sweep and the resilience study (:mod:`.experiments`, :mod:`.resilience`, both
over :mod:`.sweep`), the equilibria of the dispersion (:mod:`.equilibria`) and the pure offline closed loop
(:mod:`.offline`) they and the tests use.
"""
