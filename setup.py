"""Build of the optional compiled fusion kernels; everything else about the package is in pyproject.toml.

``hoov_edge/fusion/_ckernels.c`` is built where a C compiler is found. It must keep every floating-point
operation as written (no FMA contraction, no fast-math): ``hoov_edge.fusion.native`` checks at first use
that it reproduces the Python kernels bit for bit and falls back to them if not. Without a compiler the
build is skipped (``optional``) and the package runs on the Python kernels.
"""

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext


class _BuildExt(build_ext):
    def build_extensions(self) -> None:
        msvc = self.compiler.compiler_type == "msvc"
        for ext in self.extensions:
            ext.extra_compile_args = (
                ["/O2", "/fp:precise"] if msvc else ["-O2", "-std=c11", "-ffp-contract=off", "-fno-fast-math",
                                                     "-Wall", "-Wextra"]
            )  # fmt: skip
        super().build_extensions()


setup(
    ext_modules=[Extension("hoov_edge.fusion._ckernels", ["hoov_edge/fusion/_ckernels.c"], optional=True)],
    cmdclass={"build_ext": _BuildExt},
)
