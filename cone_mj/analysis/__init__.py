"""The read side of run directories (reports, statistics, figures): room for the report issue."""
