"""PySPH's square droplet example resized to pddo's `cases/square_droplet.toml` geometry.

PySPH ships `pysph.examples.surface_tension.square_droplet` (Morris CSF scheme by default):
a 1 m x 1 m periodic box, dx = 0.0125 (80 x 80 = 6400 particles, as pddo's scene), one density
(rho0 = 1), kinematic viscosity 0.2, c0 = 20, sigma = 1 and a 0.3 m square drop. This subclass
changes only what the comparison needs:

* the drop is the 0.6 m square [0.2, 0.8]^2 of pddo's scene (48 x 48 = 2304 particles);
* nothing else: PySPH's own `--openmp` switches OpenMP on (threads: OMP_NUM_THREADS).

Everything else is the example's (its fluid parameters, scheme, kernel, integrator); use
`--timestep` and `--tf` / `--max-steps` of PySPH's Application for the time stepping.

    python pysph_square_droplet.py --openmp --timestep 8e-5 --tf 0.04 -d OUT --pfreq 1000000
"""

import sys

from pysph.examples.surface_tension import square_droplet as example

DROP_MIN, DROP_MAX = 0.2, 0.8


class PddoSquareDroplet(example.SquareDroplet):
    def create_particles(self):
        [fluid] = super().create_particles()
        x, y = fluid.x, fluid.y
        inside = (x > DROP_MIN) & (x < DROP_MAX) & (y > DROP_MIN) & (y < DROP_MAX)
        fluid.color[:] = 0.0
        fluid.color[inside] = 1.0
        print("drop: %d particles in [%g, %g]^2" % (inside.sum(), DROP_MIN, DROP_MAX))
        return [fluid]


if __name__ == "__main__":
    app = PddoSquareDroplet(fname="square_droplet")
    app.run()
    sys.exit(0)
