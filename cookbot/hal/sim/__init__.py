"""The PyBullet PR2 kitchen backend; imported only for ``--backend sim`` and ``cookbot sim``."""
