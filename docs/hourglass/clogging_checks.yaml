- name: 'hourglass: Beverloo C'
  measured: 0.46219369051598275
  expected: 0.5-0.7
  tolerance: range (fit +/- 0.026; fit over 24 runs, D0/d >= 4, R^2 = 0.9888)
  source: Beverloo, Leniger & van de Velde 1961, Chem. Eng. Sci. 15, 260; ranges as in Nedderman 1992, Statics and
    Kinematics of Granular Materials, ch. 10
  passed: false
  plot_path: beverloo.png
- name: 'hourglass: Beverloo k'
  measured: 1.0585127215816463
  expected: 1.0-3.0
  tolerance: range (fit +/- 0.091; fit over 24 runs, D0/d >= 4, R^2 = 0.9888)
  source: Beverloo, Leniger & van de Velde 1961, Chem. Eng. Sci. 15, 260; ranges as in Nedderman 1992, Statics and
    Kinematics of Granular Materials, ch. 10
  passed: true
  plot_path: beverloo.png
- name: 'hourglass: steady flow while the fill height falls'
  measured: 0.11405121138181597
  expected: '0'
  tolerance: <= 0.1 (worst of 4 equal-time parts vs the window's W; 8 runs, fill levels 23->13 mm, 23->13 mm, 23->13
    mm, 23->13 mm, 23->13 mm, 23->13 mm, 23->13 mm, 23->13 mm)
  source: Janssen 1895 (pressure at the orifice saturates once the bed is deeper than ~ the silo diameter), so W
    does not depend on the fill height; Nedderman 1992 ch. 10
  passed: false
  plot_path: steady_flow.png
- name: 'hourglass: clogging rises below D0/d ~ 5'
  measured: 0.4375
  expected: '> 0 with disjoint intervals'
  tolerance: '95 % Wilson: below 5: 7/16 [0.23, 0.67], at or above: 0/16 [0.00, 0.19]'
  source: 'Zuriguel et al. 2005, Phys. Rev. E 71, 051303 (3-D silo of spheres: the mean avalanche size diverges
    near D0/d = 4.9; clogging becomes rare above)'
  passed: true
  plot_path: clogging.png
