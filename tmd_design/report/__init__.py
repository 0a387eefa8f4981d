"""Writing results: atomic output folders, summary.json, Markdown (and HTML) reports."""
