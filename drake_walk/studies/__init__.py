"""Studies: measurements made with the library, apart from it.

- `bench`: `drake-walk bench`, our methods timed against what a Drake user would pick
  instead.
- `sweep`: `drake-walk sweep`, campaigns of walks over scenario fields on Dask (needs
  the `sweep` extra: `pip install 'drake-walk[sweep]'`).
- `tune`: `drake-walk robots tune`, a coordinate search of a robot's gait and leg
  gains by short walks, the best written back into its description.
- `iss`: `drake-walk iss`, the input-to-state stability study of Sec. V.

Nothing in the library imports from here.
"""
