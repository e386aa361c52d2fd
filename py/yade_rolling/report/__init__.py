"""The comparison report (scripts/report.py): the suite and its HTML, and the tables and figures of each
study read from its committed record, one module per study. What callers use is imported here."""
from .suite import HERTZ_SUITE, counted, findings_markdown, run_suite, scorecard_markdown, scorecard_rows, write
from .common import collapsed, figure_md, log
from .html import _html, browser_check
from .performance import bench_markdown, cache_markdown, contact_arrays_markdown, fused_markdown, instructions_markdown, kernels_markdown
from .piles import load_sandpile_records, sandpile_full_facts, sandpile_full_markdown, sweep_markdown
from .triaxial import batch_jobs, searches_markdown, triaxial_markdown
from .peers import hold_markdown, peers_cost_markdown, peers_hertz_markdown, peers_markdown
from .repose import repose_facts, repose_markdown

__all__ = ['HERTZ_SUITE', 'counted', 'findings_markdown', 'run_suite', 'scorecard_markdown', 'scorecard_rows', 'write', 'collapsed', 'figure_md', 'log', '_html', 'browser_check', 'bench_markdown', 'cache_markdown', 'contact_arrays_markdown', 'fused_markdown', 'instructions_markdown', 'kernels_markdown', 'load_sandpile_records', 'sandpile_full_facts', 'sandpile_full_markdown', 'sweep_markdown', 'batch_jobs', 'searches_markdown', 'triaxial_markdown', 'hold_markdown', 'peers_cost_markdown', 'peers_hertz_markdown', 'peers_markdown', 'repose_facts', 'repose_markdown']
