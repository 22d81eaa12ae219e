"""Training the ``lseg-mini`` segmenter.

sources.py   where frames come from: the simulator, a folder, a real data set (one interface)
labels.py    each image's label set and per-pixel targets
network.py   the network and its ONNX export
train.py     the training loop (``adverbnav train-seg``)
quantize.py  the int8 file of an export (``adverbnav quantize-seg``; train-seg writes it too)
commands.py  the ``train-seg`` and ``quantize-seg`` subcommands
"""
