"""The run drivers: one skeleton (`driver`) that J-curve (`jcurve`) and phase-field
(`phasefield`, with the rules of `resolution` and `pathcontrol`) runs fill in, from a resolved
case to a result folder."""
