"""The repository stays small enough to clone in a moment: no tracked file over 5 MB, and the tracked tree (the
working-tree sizes of `git ls-files`) at most 30 MB. A run's large records belong outside git (`./mpsfem pack` makes
the small copy that may go in)."""

from __future__ import annotations

from repository_files import ROOT, repository_files

MB = 1_000_000
LARGEST_FILE = 5 * MB
LARGEST_TREE = 30 * MB


def test_no_tracked_file_is_over_5_mb_and_the_tree_is_at_most_30_mb():
    sizes = {path.relative_to(ROOT): path.lstat().st_size for path in repository_files()}
    total = sum(sizes.values())
    too_large = sorted(((size, path) for path, size in sizes.items() if size > LARGEST_FILE), reverse=True)
    problems = [f"{path}: {size / MB:.1f} MB (at most {LARGEST_FILE / MB:.0f} MB)" for size, path in too_large]
    if total > LARGEST_TREE:
        largest = sorted(((size, path) for path, size in sizes.items()), reverse=True)[:10]
        problems.append(f"the tracked tree: {total / MB:.1f} MB in {len(sizes)} files (at most "
                        f"{LARGEST_TREE / MB:.0f} MB); the largest: "
                        + ", ".join(f"{path} {size / MB:.1f} MB" for size, path in largest))
    assert not problems, "\n".join(problems)
