"""nbconvert's ExecutePreprocessor, tolerant of Debian 12's ipywidgets 6.

ipywidgets 6 opens its widgets' comms without the "state" that nbclient 0.7
reads from every jupyter.widget comm (a KeyError stops the run). Such comms
are left alone here, as a notebook server without the widgets' JavaScript
leaves them; everything else executes as `jupyter nbconvert --execute` does.
Used by the notebook's test (tests/CMakeLists.txt):
    python3 -m nbconvert --execute --to notebook \\
        --Exporter.default_preprocessors="['notebook_executor.Executor']" NOTEBOOK
"""

from nbconvert.preprocessors import ExecutePreprocessor


class Executor(ExecutePreprocessor):
    def on_comm_open_jupyter_widget(self, msg):
        if "state" not in msg["content"].get("data", {}):
            return None
        return super().on_comm_open_jupyter_widget(msg)
