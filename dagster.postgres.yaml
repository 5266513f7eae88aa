# Dagster instance settings for gearcore on PostgreSQL (several machines / many runs).
#
# Copy to $DAGSTER_HOME/dagster.yaml instead of dagster.yaml (needs dagster-postgres, a project
# dependency). Run history, event logs, schedules and sensor state then live in PostgreSQL, so
# webservers, daemons and run workers on several machines share one instance. The Optuna
# studies can use the same server: pass an RDB URL to `gearcore optimize --storage` or set
# GEARCORE_OPT_STORAGE for the optimisation assets, e.g.
#   postgresql://gearcore:PASSWORD@db.example.internal:5432/gearcore
# and every `gearcore optimize --workers N` process or Dagster run on any machine adds trials
# to the same study (the study name is derived from the experiment file and the settings).
#
# Connection settings come from the environment, never from this file:
#   GEARCORE_PG_HOST, GEARCORE_PG_PORT, GEARCORE_PG_USER, GEARCORE_PG_PASSWORD, GEARCORE_PG_DB
# A local throw-away server for trying this out: scripts/postgres.sh start /tmp/gearcore-pg
# (loopback only, trust authentication: not for production).

storage:
  postgres:
    postgres_db:
      # psycopg2 explicitly: SQLAlchemy 2.1 maps a bare postgresql:// to psycopg 3, with which
      # dagster-postgres' event NOTIFY fails
      scheme: postgresql+psycopg2
      hostname:
        env: GEARCORE_PG_HOST
      port:
        env: GEARCORE_PG_PORT
      username:
        env: GEARCORE_PG_USER
      password:
        env: GEARCORE_PG_PASSWORD
      db_name:
        env: GEARCORE_PG_DB

concurrency:
  runs:
    max_concurrent_runs: 8
    tag_concurrency_limits:
      # one Optuna study at a time (runs of the optimisation job carry gearcore/study)
      - key: "gearcore/study"
        limit: 1

telemetry:
  enabled: false
