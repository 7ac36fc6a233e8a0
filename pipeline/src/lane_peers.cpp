// placeholder: being written for issue 6
