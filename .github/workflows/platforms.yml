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

  windows:
    needs: release
    runs-on: windows-2022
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
          python-version: "3.11"
      - name: the module lane (the Windows CPython, no Wine)
        run: |
          python -m pip install --disable-pip-version-check numpy pytest
          mkdir addon && unzip -q dist/rovis_blender-*-windows-x64.zip -d addon
          ROVIS_PACKAGE_PARENT="$(cygpath -w "$PWD/addon/rovis_blender")" python tests/windows/test_windows_module.py
      - name: the add-on lane (bpy 4.5, Python 3.11)
        run: |
          python -m pip install --disable-pip-version-check "bpy==4.5.*"
          python tests/blender/run_lane.py --bpy-python python --zip dist/rovis_blender-*-windows-x64.zip \
            --install extension tests/blender/test_addon.py tests/blender/test_head.py tests/blender/test_generate.py \
            tests/blender/test_export.py tests/blender/test_circular.py tests/blender/test_audio.py \
            tests/blender/test_rigs.py tests/blender/test_characters.py tests/blender/test_textured_gltf.py

  macos:
    needs: release
    runs-on: macos-14
    timeout-minutes: 60
    steps:
      - uses: actions/checkout@v4
      - uses: actions/download-artifact@v4
        with:
          name: dist
          path: dist
      - uses: actions/setup-python@v5
        with:
          python-version: "3.11"
      # The module lane's checks name the Windows build today (its .pyd, its paths); they are
      # generalised when scripts/build-release makes the macOS artifacts.
      - name: the module lane
        run: |
          zip=$(ls dist/rovis_blender-*-macos-arm64.zip 2>/dev/null) ||
            { echo "no macos-arm64 artifact: scripts/build-release does not build macOS yet (issue 18)"; exit 1; }
          python -m pip install --disable-pip-version-check numpy pytest
          mkdir addon && unzip -q "$zip" -d addon
          ROVIS_PACKAGE_PARENT="$PWD/addon/rovis_blender" python tests/windows/test_windows_module.py
      - name: the add-on lane (bpy 4.5, Python 3.11)
        run: |
          python -m pip install --disable-pip-version-check "bpy==4.5.*"
          python tests/blender/run_lane.py --bpy-python python --zip dist/rovis_blender-*-macos-arm64.zip \
            --install extension tests/blender/test_addon.py tests/blender/test_head.py tests/blender/test_generate.py \
            tests/blender/test_export.py tests/blender/test_circular.py tests/blender/test_audio.py \
            tests/blender/test_rigs.py tests/blender/test_characters.py tests/blender/test_textured_gltf.py
