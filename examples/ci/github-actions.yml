# A GitHub Actions job that builds skinbake on Debian 12, renders the bundled example and checks
# it against examples/ci/goldens. Copy to .github/workflows/ in a project that vendors skinbake.
name: skinbake regression
on: [push, pull_request]
jobs:
  render-check:
    runs-on: ubuntu-latest
    container: debian:12
    steps:
      - uses: actions/checkout@v4
      - name: Render and check against goldens
        run: bash examples/ci/check_example.sh
      - name: Keep the report and the failing frames
        if: always()
        uses: actions/upload-artifact@v4
        with:
          name: skinbake-check
          path: out/ci/
      - name: Show the results as tests
        if: always()
        uses: mikepenz/action-junit-report@v4
        with:
          report_paths: out/ci/junit.xml
