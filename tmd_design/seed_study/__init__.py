"""The seed study (the 2-DOF brake-moan study this project started from) as an application of the
public API: its hosts and claims are computed from the shipped problems, never restated."""
