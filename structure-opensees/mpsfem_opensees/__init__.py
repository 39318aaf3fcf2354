"""mpsfem-opensees: the beam structure participant on OpenSees (openseespy), case keys and protocol as fem-beam's
(structure-opensees/CASE.md). Run as `python -m mpsfem_opensees --case FILE --output DIR [--endpoint ...]`."""
