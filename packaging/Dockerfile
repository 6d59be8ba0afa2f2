# skinbake in a container: a multi-stage build from Debian 12.
#   docker build -f packaging/Dockerfile -t skinbake .
#   docker run --rm -v "$PWD:/work" skinbake render /work/anim.glb /work/out
# The build stage builds the Debian package; the runtime stage installs only that package, so
# its packages are exactly the .deb's Depends (Mesa's EGL and llvmpipe included, no compilers).
FROM debian:12 AS build
WORKDIR /src
COPY . .
RUN bash scripts/setup.sh \
 && cmake -S . -B build-package -G Ninja -DCMAKE_BUILD_TYPE=Release -DSKINBAKE_BUILD_TESTS=OFF \
      -DSKINBAKE_BUILD_BENCH=OFF \
 && cmake --build build-package \
 && (cd build-package && cpack -G DEB)

FROM debian:12 AS runtime
COPY --from=build /src/build-package/skinbake_*.deb /tmp/
RUN apt-get update \
 && apt-get install -y --no-install-recommends /tmp/skinbake_*.deb \
 && rm -rf /var/lib/apt/lists/* /tmp/skinbake_*.deb \
 && useradd --create-home --uid 1000 skinbake
USER skinbake
WORKDIR /home/skinbake
ENTRYPOINT ["skinbake"]
CMD ["--help"]
