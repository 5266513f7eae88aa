"""Dagster code location of the gearcore platform (thin: assets call gear_core)."""
