"""Build of the optional compiled extensions; everything else about the package is in pyproject.toml.

Both are built where a C compiler is found; without one the build is skipped (``optional``) and the
package runs on its Python code, with the same results.

* ``hoov_edge/fusion/_ckernels.c``, the per-sample fusion kernels. It must keep every floating-point
  operation as written (no FMA contraction, no fast-math): ``hoov_edge.fusion.native`` checks at first use
  that it reproduces the Python kernels bit for bit and falls back to them if not.
* ``hoov_edge/transport/_cwire.c``, the serial frame decoder's path for intact IMU batches, with the
  firmware core's CRC and COBS sources (``firmware/core/src``); ``hoov_edge.transport.codec.native_decoder``
  checks it against the Python decoder at first use.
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
    ext_modules=[
        Extension("hoov_edge.fusion._ckernels", ["hoov_edge/fusion/_ckernels.c"], optional=True),
        Extension(
            "hoov_edge.transport._cwire",
            # the wristband's own CRC and COBS code (firmware/core), compiled into the host decoder
            ["hoov_edge/transport/_cwire.c", "firmware/core/src/crc16.c", "firmware/core/src/cobs.c"],
            include_dirs=["firmware/core/include"],
            depends=[f"firmware/core/include/hoov/{h}.h" for h in ("cobs", "crc16", "error", "protocol")],
            optional=True,
        ),
    ],
    cmdclass={"build_ext": _BuildExt},
)
