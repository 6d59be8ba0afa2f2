"""Loads a COCO keypoints file with the reference API (pycocotools, test-only, in the venv that
scripts/setup.sh --test makes) and checks what cli_annotations_test.cpp asks of it.
Usage: coco_read_back.py FILE.json IMAGES KEYPOINTS"""
import sys

from pycocotools.coco import COCO

path, images, keypoints = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
coco = COCO(path)
assert len(coco.getImgIds()) == images, coco.getImgIds()
category = coco.loadCats(coco.getCatIds())[0]
assert len(category["keypoints"]) == keypoints, category
for a, b in category["skeleton"]:
    assert 1 <= a <= keypoints and 1 <= b <= keypoints, category["skeleton"]
for image_id in coco.getImgIds():
    annotations = coco.loadAnns(coco.getAnnIds(imgIds=[image_id]))
    assert len(annotations) == 1, annotations
    a = annotations[0]
    assert len(a["keypoints"]) == 3 * keypoints
    assert a["num_keypoints"] == sum(1 for v in a["keypoints"][2::3] if v > 0)
    x, y, w, h = a["bbox"]
    assert w > 0 and h > 0 and a["area"] > 0
    for u, v, visible in zip(a["keypoints"][0::3], a["keypoints"][1::3], a["keypoints"][2::3]):
        assert visible in (0, 1, 2)
        if visible:
            image = coco.loadImgs([image_id])[0]
            assert 0 <= u < image["width"] and 0 <= v < image["height"], (u, v)
print("ok")
