"""One module per domain (geometry, contact, optimization, dynamics, rig, report).

Every module here is picked up by :mod:`pipelines.definitions`: assets, asset checks, sensors,
schedules and jobs defined at module scope are collected automatically.
"""
