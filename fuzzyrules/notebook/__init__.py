"""Jupyter display of the library's objects: documents, controllers, systems, evaluation outputs,
explanations and simulation results show as HTML tables, with figures (membership functions, paths)
embedded as PNG. The objects' `_repr_html_` methods call `html`; matplotlib is imported only when a figure
is drawn (`figures`), so importing the library stays light.
"""
