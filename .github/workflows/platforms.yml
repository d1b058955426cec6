# The release artifacts, built once on Debian 12 as on the project's own machine
# (scripts/build-release), then tested on the platforms that machine cannot be: real Windows and
# macOS runners run the module lane and the add-on lane (PyPI's bpy module, the official Blender
# build) on the artifacts exactly as users download them. Ready for when the project has a
# GitHub remote; nothing here runs in the project's own CI (.ci/run).
name: platforms
on:
  push:
  pull_request:
  workflow_dispatch:

jobs:
  release:
    runs-on: ubuntu-24.04
    container: debian:12
    timeout-minutes: 120
    steps:
      - run: apt-get update && apt-get install -y --no-install-recommends git ca-certificates
      - uses: actions/checkout@v4
      - uses: actions/cache@v4
        with:
          path: ~/.cache/rovis/release
          key: release-${{ hashFiles('scripts/build-release', 'cmake/toolchains/**', 'cmake/deps/**') }}
      - run: scripts/build-release
      - uses: actions/upload-artifact@v4
        with:
          name: dist
          path: build/dist/

  # Each platform's artifacts on a real machine of it, for each Python its Blenders use: the
  # module lane (tests/release/test_release_module.py) and the add-on lane in PyPI's official bpy.
  test:
    needs: release
    strategy:
      fail-fast: false
      matrix:
        include:
          - {os: windows-2022, platform: windows-x64, python: "3.11", bpy: "4.5.*", suffix: .cp311-win_amd64.pyd}
          - {os: windows-2022, platform: windows-x64, python: "3.13", bpy: "5.2.*", suffix: .cp313-win_amd64.pyd}
          - {os: macos-14, platform: macos-arm64, python: "3.11", bpy: "4.5.*", suffix: .cpython-311-darwin.so}
          - {os: macos-14, platform: macos-arm64, python: "3.13", bpy: "5.2.*", suffix: .cpython-313-darwin.so}
          - {os: macos-13, platform: macos-x64, python: "3.11", bpy: "4.5.*", suffix: .cpython-311-darwin.so}
          - {os: ubuntu-22.04, platform: linux-x64, python: "3.11", bpy: "4.2.*", suffix: .cpython-311-x86_64-linux-gnu.so}
          - {os: ubuntu-22.04, platform: linux-x64, python: "3.13", bpy: "5.2.*", suffix: .cpython-313-x86_64-linux-gnu.so}
    runs-on: ${{ matrix.os }}
    timeout-minutes: 60
    defaults:
      run:
        shell: bash
    steps:
      - uses: actions/checkout@v4
      - uses: actions/download-artifact@v4
        with:
          name: dist
          path: dist
      - uses: actions/setup-python@v5
        with:
          python-version: ${{ matrix.python }}
      - name: the module lane
        run: |
          python -m pip install --disable-pip-version-check numpy
          mkdir addon && unzip -q dist/rovis_blender-*-${{ matrix.platform }}.zip -d addon
          parent="$PWD/addon/rovis_blender"
          [ "$RUNNER_OS" = Windows ] && parent=$(cygpath -w "$parent")
          ROVIS_PACKAGE_PARENT="$parent" ROVIS_MODULE_SUFFIX=${{ matrix.suffix }} python tests/release/test_release_module.py
      - name: the add-on lane (bpy ${{ matrix.bpy }})
        run: |
          python -m pip install --disable-pip-version-check "bpy==${{ matrix.bpy }}" pytest
          python tests/blender/run_lane.py --bpy-python python --zip dist/rovis_blender-*-${{ matrix.platform }}.zip \
            --install extension tests/blender/test_*.py
