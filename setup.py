"""The optional native code (engine/native.py); everything else is declared in pyproject.toml.

`optional`: without a C compiler the install still works and teamplay runs the Python
references. No floating-point contraction (fused multiply-add), so every operation rounds as
CPython's own does.
"""

from setuptools import Extension, setup

setup(
    ext_modules=[
        Extension(
            name,
            sources=[source],
            depends=["engine/_strict.h"],  # the strict flag both modules share
            optional=True,
            extra_compile_args=["-ffp-contract=off"],
        )
        for name, source in (
            ("teamplay.engine._kinematics", "engine/_kinematics.c"),
            ("teamplay.dsl._kernels", "dsl/_kernels.c"),
        )
    ]
)
