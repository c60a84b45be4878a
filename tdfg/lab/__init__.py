"""A virtual test lab for tuned gyros in the manner of the field's DTG test procedures: a station
(local-level frame, the Earth's rate and gravity on the case, dividing head, rate table, shaker,
angular vibrator), the tests, and the spec sheet (docs/lab.md)."""
