"""Studies: cases, shared stages, parallel and Dask execution, resumable results.

See :func:`railvib.study.runner.run_study`.
"""
from railvib.study.runner import CaseOutcome, finished_cases, run_study

__all__ = ["run_study", "CaseOutcome", "finished_cases"]
