- name: 'hourglass: Beverloo C'
  measured: 0.45098237284383424
  expected: 0.5-0.7
  tolerance: range (fit +/- 0.043; fit over 9 runs, D0/d >= 4, R^2 = 0.9897)
  source: Beverloo, Leniger & van de Velde 1961, Chem. Eng. Sci. 15, 260; ranges as in Nedderman 1992, Statics and
    Kinematics of Granular Materials, ch. 10
  passed: false
  plot_path: beverloo.png
- name: 'hourglass: Beverloo k'
  measured: 1.0019149879012272
  expected: 1.0-3.0
  tolerance: range (fit +/- 0.16; fit over 9 runs, D0/d >= 4, R^2 = 0.9897)
  source: Beverloo, Leniger & van de Velde 1961, Chem. Eng. Sci. 15, 260; ranges as in Nedderman 1992, Statics and
    Kinematics of Granular Materials, ch. 10
  passed: true
  plot_path: beverloo.png
- name: 'hourglass: steady flow while the fill height falls'
  measured: 0.11405121138181597
  expected: '0'
  tolerance: <= 0.1 (worst of 4 equal-time parts vs the window's W; 3 runs, fill levels 23->13 mm, 23->13 mm, 23->13
    mm)
  source: Janssen 1895 (pressure at the orifice saturates once the bed is deeper than ~ the silo diameter), so W
    does not depend on the fill height; Nedderman 1992 ch. 10
  passed: false
  plot_path: steady_flow.png
- name: 'hourglass: clogging rises below D0/d ~ 5'
  measured: 0.5
  expected: '> 0 with disjoint intervals'
  tolerance: '95 % Wilson: below 5: 3/6 [0.19, 0.81], at or above: 0/6 [0.00, 0.39]'
  source: 'Zuriguel et al. 2005, Phys. Rev. E 71, 051303 (3-D silo of spheres: the mean avalanche size diverges
    near D0/d = 4.9; clogging becomes rare above)'
  passed: false
  plot_path: clogging.png
