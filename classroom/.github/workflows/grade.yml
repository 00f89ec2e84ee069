# Grade a student's notebooks on every push (GitHub Classroom or a plain fork).
#
# Copy the folder classroom/.github of the course repository to the ROOT of the
# student repository (so that this file is .github/workflows/grade.yml there). It
# checks out the course repository and runs `make grade` on the student's notebooks:
# each exercise's solution cell runs against the canonical check of the course, never
# against the check cells of the student's copy. The summary appears on the run's page.
#
# Repository (or organization) variables, Settings > Secrets and variables > Actions:
#   COURSE_REPOSITORY  required: owner/name of the course repository, as in its
#                      _config.yml (repository.url = https://github.com/<owner>/<name>)
#   COURSE_REF         optional: branch or tag of the course to grade against (main)
#   SUBMISSION_DIR     optional: folder of the notebooks in the student repository (.)
# The instructors page of the course site explains the set-up.
name: Grade the exercises

on:
  push:
  workflow_dispatch:

permissions:
  contents: read

jobs:
  grade:
    runs-on: ubuntu-latest
    timeout-minutes: 30
    env:
      COURSE_REPOSITORY: ${{ vars.COURSE_REPOSITORY }}
      COURSE_REF: ${{ vars.COURSE_REF || 'main' }}
      SUBMISSION_DIR: ${{ vars.SUBMISSION_DIR || '.' }}
    steps:
      - name: Check the settings
        if: env.COURSE_REPOSITORY == ''
        run: |
          echo "::error::Set the Actions variable COURSE_REPOSITORY to the course repository (owner/name)."
          exit 1

      - name: Check out the student's notebooks
        uses: actions/checkout@v5
        with:
          path: submission

      - name: Check out the course (canonical checks, grader)
        uses: actions/checkout@v5
        with:
          repository: ${{ env.COURSE_REPOSITORY }}
          ref: ${{ env.COURSE_REF }}
          path: course

      - name: Set up Python
        uses: actions/setup-python@v6
        with:
          python-version: "3.11"
          cache: pip
          cache-dependency-path: course/requirements.txt

      - name: Grade
        working-directory: course
        run: >-
          make grade
          SUBMISSION="$GITHUB_WORKSPACE/submission/$SUBMISSION_DIR"
          REPORT="$GITHUB_WORKSPACE/grade/report.json"

      - name: Write the job summary
        if: always()
        run: |
          if [ -f grade/report.md ]; then
            cat grade/report.md >> "$GITHUB_STEP_SUMMARY"
          else
            echo "Grading did not complete: see the Grade step's log." >> "$GITHUB_STEP_SUMMARY"
          fi

      - name: Keep the reports (JSON, Markdown, JUnit XML)
        if: always()
        uses: actions/upload-artifact@v6
        with:
          name: grade-report
          path: grade/
          if-no-files-found: ignore
