"""Reading and analysing cfddem runs: logs, dumps, fluid snapshots, groups, figures."""
