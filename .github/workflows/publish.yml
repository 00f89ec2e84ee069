# Publish the course: on every push to main, build the site with the README's
# command (`make book`: the pinned requirements.txt, strict, offline-clean) and
# deploy it to GitHub Pages with the official Pages actions; push the student
# notebooks (_build/student/*.ipynb) to the branch `student-notebooks`, where the
# site's Colab buttons open them.
#
# The repository's address is set once, in _config.yml (repository.url); this
# workflow reads it from there and warns when it is not the repository it runs in
# (a fork that has not set it yet would publish buttons that open the original).
#
# Run it by hand (Actions -> Publish the course -> Run workflow) with
# site = term to publish the term site instead (`make book-term`: no solutions).
# Instructors: see the book's "For instructors" page, "Publishing the course".
name: Publish the course

on:
  push:
    branches: [main]
  workflow_dispatch:
    inputs:
      site:
        description: "Which site to publish: course (with solutions) or term (no solutions)"
        type: choice
        options: [course, term]
        default: course

# Nothing by default; each job asks for what it needs.
permissions: {}

concurrency:
  group: pages
  cancel-in-progress: false

jobs:
  build:
    runs-on: ubuntu-latest
    timeout-minutes: 30
    permissions:
      contents: write # push the student-notebooks branch
    env:
      SITE: ${{ inputs.site || 'course' }}
    steps:
      - uses: actions/checkout@v5

      - uses: actions/setup-python@v6
        with:
          python-version: "3.11"

      - name: Repository URL (from _config.yml)
        id: repo
        run: |
          url=$(python3 -c 'import re, sys; t = open("_config.yml").read(); m = re.search(r"^repository:\s*\n\s+url:\s*(\S+)", t, re.M); print(m.group(1) if m else "")')
          echo "url=$url" >> "$GITHUB_OUTPUT"
          here="${GITHUB_SERVER_URL}/${GITHUB_REPOSITORY}"
          if [ "${url%/}" != "$here" ]; then
            echo "::warning file=_config.yml::repository.url is '$url' but this repository is '$here': the site's repository, Binder and Colab buttons point elsewhere. Set repository.url in _config.yml."
          fi

      - name: Build the site (the README's command)
        run: make book

      - name: Build the term site (no solutions)
        if: env.SITE == 'term'
        run: make book-term

      - name: The site is offline-clean (no third-party asset or script)
        run: .venv/bin/python -m pytest -q -p no:cacheprovider tests/test_site/test_site_static.py tests/test_site/test_site_scripts.py

      - name: Push the student notebooks to the student-notebooks branch
        if: env.SITE == 'course'
        env:
          SOURCE_URL: ${{ steps.repo.outputs.url }}
        run: |
          set -euo pipefail
          dest="$RUNNER_TEMP/student-notebooks"
          if git fetch --depth 1 origin student-notebooks; then
            git worktree add --detach "$dest" FETCH_HEAD
          else
            git worktree add --detach "$dest"
            git -C "$dest" checkout --quiet --orphan student-notebooks
            git -C "$dest" rm -r --quiet --force .
          fi
          find "$dest" -maxdepth 1 -name '*.ipynb' -delete
          cp _build/student/*.ipynb "$dest"/
          cd "$dest"
          git add -- *.ipynb
          git add --update .
          if git diff --cached --quiet; then
            echo "student notebooks unchanged"
            exit 0
          fi
          git -c user.name="github-actions[bot]" \
              -c user.email="41898282+github-actions[bot]@users.noreply.github.com" \
              commit --quiet -m "Student notebooks built from ${SOURCE_URL} at ${GITHUB_SHA}"
          git push origin HEAD:refs/heads/student-notebooks

      - uses: actions/configure-pages@v6

      - uses: actions/upload-pages-artifact@v3
        with:
          path: ${{ env.SITE == 'term' && '_build/term/html' || '_build/html' }}

  deploy:
    needs: build
    runs-on: ubuntu-latest
    timeout-minutes: 10
    permissions:
      pages: write # deploy to GitHub Pages
      id-token: write # prove the deployment comes from this workflow
    environment:
      name: github-pages
      url: ${{ steps.deployment.outputs.page_url }}
    steps:
      - id: deployment
        uses: actions/deploy-pages@v5
