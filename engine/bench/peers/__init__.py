"""Side-by-side benchmark of vtap against LAMMPS and LIGGGHTS on the same beds (issue 7). Entry: bench_peers.py."""
