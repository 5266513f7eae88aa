# Dagster instance settings for the gearcore platform.
#
# The Makefile exports DAGSTER_HOME=<project>/.dagster_home (absolute; Dagster refuses relative
# paths) and copies this file there, so run history, event logs and schedules persist in SQLite
# under .dagster_home/ (never a temporary home). PostgreSQL for several machines: see
# dagster.postgres.yaml.

storage:
  sqlite:
    base_dir:
      env: DAGSTER_HOME

concurrency:
  runs:
    max_concurrent_runs: 4
    tag_concurrency_limits:
      # one Optuna study at a time: runs that drive a study carry the tag gearcore/study=<name>
      - key: "gearcore/study"
        limit: 1

telemetry:
  enabled: false
