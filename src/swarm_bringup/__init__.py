"""Launching a run: the launcher (:mod:`.launch`, with :mod:`.live`, :mod:`.graph`, :mod:`.composition`,
:mod:`.supervisor`, :mod:`.dds`), the parameter files (:mod:`.parameters`, ``config/``) and the demo."""
