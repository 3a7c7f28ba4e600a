"""The README's REINFORCE loop runs as written (one batch instead of fifty)."""

import contextlib
import io
import re


def test_readme_reinforce_loop_runs(root):
    text = (root / "python" / "README.md").read_text(encoding="utf-8")
    blocks = re.findall(r"```python\n(.*?)```", text, flags=re.S)
    loop = next(b for b in blocks if "grad_log_prob_batch" in b and "for batch in range(50)" in b)
    assert len(loop.strip().splitlines()) <= 25
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        exec(loop.replace("range(50)", "range(1)"), {})
    batch, mean = out.getvalue().split()
    assert batch == "0" and 8.0 <= float(mean) <= 500.0
